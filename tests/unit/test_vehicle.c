/* test_vehicle.c: vehicle_body, tire and brake against closed forms and energy balances:
 * ABC coastdown, constant-force acceleration, standstill holding, grade, tire slip and its loss,
 * an inertia jump at the tire (a clutch locking), the brake force, parameter errors. */
#include "testlib.h"
#include "testsim.h"

#define G_N 9.80665
#define LBF 4.4482216152605
#define MPH 0.44704

/* ---- coastdown: m dv/dt = -(A + B v + C v^2), 4AC > B^2 ---------------------------------- */

static void coastdown(void) {
  const double m = 1600, A = 30 * LBF, B = 0.3 * LBF / MPH, C = 0.02 * LBF / (MPH * MPH), v0 = 30;
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='220'/>"
      "<block name='F0' type='constant'><param name='value' value='0'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1600'/>"
      "<param name='A' value='30' unit='lbf'/><param name='B' value='0.3' unit='lbf/mph'/>"
      "<param name='C' value='0.02' unit='lbf/mph^2'/><param name='v0' value='30'/></block>"
      "<wire from='F0' to='veh.F'/></diagram>";
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int v = ts_trace(s, "veh.v", 0), ke = ts_trace(s, "veh.KE", 0), er = ts_trace(s, "veh.E_road", 0),
      x = ts_trace(s, "veh.x", 0), a = ts_trace(s, "veh.a", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  const double D = sqrt(4 * A * C - B * B), th0 = atan((2 * C * v0 + B) / D);
  const double t_stop = 2 * m / D * (th0 - atan(B / D));
  double worst = 0, eworst = 0, vmin = 0, aworst = 0;
  const double ke0 = 0.5 * m * v0 * v0;
  for (long k = 0; k < s->n; k++) {
    double t = s->t[k];
    vmin = tl_min(vmin, s->v[v][k]);
    eworst = tl_worst(eworst, fabs(s->v[ke][k] + s->v[er][k] - ke0) / ke0);
    if (t < t_stop - 0.02) {
      double ref = (D * tan(th0 - t * D / (2 * m)) - B) / (2 * C);
      worst = tl_worst(worst, fabs(s->v[v][k] - ref));
      double vv = s->v[v][k];
      aworst = tl_worst(aworst, fabs(s->v[a][k] + (A + B * vv + C * vv * vv) / m));
    } else if (t > t_stop + 0.02) {
      worst = tl_worst(worst, fabs(s->v[v][k]));
      aworst = tl_worst(aworst, fabs(s->v[a][k]));
    }
  }
  CHECK(t_stop > 150 && t_stop < 210); /* the test exercises the stop (191 s) */
  CHECK(worst < 1e-6);
  CHECK(aworst < 1e-9);
  CHECK(vmin >= 0);          /* never backwards */
  CHECK(eworst < 1e-9);      /* KE0 = KE + E_road, also across the stop */
  CHECK_NEAR(ts_last(s, v), 0, 0);
  /* stopping distance: integral of v dt = (m/C) ln(...) for the decaying branch; compare
   * with the numerical quadrature of the closed form instead */
  double dist = 0;
  const int nq = 200000;
  for (int i = 0; i < nq; i++) {
    double t = (i + 0.5) * t_stop / nq;
    dist += (D * tan(th0 - t * D / (2 * m)) - B) / (2 * C) * t_stop / nq;
  }
  CHECK_NEAR(ts_last(s, x), dist, 1e-4 * dist);
  ts_free(s);
}

/* ---- constant force: v = F/(m + m_eq) t; KE is the translational m_dyn part only ---------- */

static void constant_force(void) {
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='10'/>"
      "<block name='F' type='constant'><param name='value' value='3200'/></block>"
      "<block name='meq' type='constant'><param name='value' value='100'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/></block>"
      "<wire from='F' to='veh.F'/><wire from='meq' to='veh.m_eq'/></diagram>";
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int v = ts_trace(s, "veh.v", 0), x = ts_trace(s, "veh.x", 0), a = ts_trace(s, "veh.a", 0),
      ke = ts_trace(s, "veh.KE", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  const double acc = 3200.0 / 1600;
  CHECK_NEAR(ts_last(s, v), acc * 10, 1e-9);
  CHECK_NEAR(ts_last(s, x), 0.5 * acc * 100, 1e-9);
  CHECK_NEAR(ts_last(s, a), acc, 1e-12);
  CHECK_NEAR(ts_last(s, ke), 0.5 * 1500 * 400, 1e-6);
  ts_free(s);
}

/* ---- standstill: no backward motion, the brake holds without work, breakaway ------------- */

static void standstill(void) {
  /* uphill 5 %, no force: stays at 0 (never reverses) */
  const char *hill =
      "<diagram format='1'><solver step='0.01' stop='5'/>"
      "<block name='F0' type='constant'><param name='value' value='0'/></block>"
      "<block name='gr' type='constant'><param name='value' value='atan(0.05)'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/>"
      "<param name='A' value='100'/></block>"
      "<wire from='F0' to='veh.F'/><wire from='gr' to='veh.grade'/></diagram>";
  ts_sim *s = ts_load_ok(hill);
  if (s) {
    int v = ts_trace(s, "veh.v", 0), x = ts_trace(s, "veh.x", 0), a = ts_trace(s, "veh.a", 0),
        eg = ts_trace(s, "veh.E_grade", 0), er = ts_trace(s, "veh.E_road", 0);
    if (ts_run_ok(s)) {
      double vmax = 0, xmax = 0, amax = 0;
      for (long k = 0; k < s->n; k++) {
        vmax = tl_worst(vmax, fabs(s->v[v][k]));
        xmax = tl_worst(xmax, fabs(s->v[x][k]));
        amax = tl_worst(amax, fabs(s->v[a][k]));
      }
      CHECK(vmax == 0 && xmax == 0 && amax == 0);
      CHECK(ts_last(s, eg) == 0 && ts_last(s, er) == 0);
    }
    ts_free(s);
  }
  /* moving at 10 m/s, brakes on (capacity 6000 N): stop; then the force rises to 4000 N at
   * 5 s (below the capacity plus A): held, the brakes do no more work; the capacity drops to 0
   * at 8 s: breakaway, accelerating at (4000 - A - B v - C v^2)/m */
  const char *brk =
      "<diagram format='1'><solver step='0.01' stop='10'/>"
      "<block name='F' type='step'><param name='time' value='5'/><param name='after' value='4000'/></block>"
      "<block name='Fb' type='step'><param name='time' value='8'/><param name='before' value='6000'/>"
      "<param name='after' value='0'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/>"
      "<param name='A' value='100'/><param name='B' value='2'/><param name='C' value='0.4'/>"
      "<param name='v0' value='10'/></block>"
      "<wire from='F' to='veh.F'/><wire from='Fb' to='veh.F_brake'/></diagram>";
  s = ts_load_ok(brk);
  if (!s) return;
  int v = ts_trace(s, "veh.v", 0), ke = ts_trace(s, "veh.KE", 0), eb = ts_trace(s, "veh.E_brake", 0),
      er = ts_trace(s, "veh.E_road", 0), a = ts_trace(s, "veh.a", 0);
  if (ts_run_ok(s)) {
    const double ke0 = 0.5 * 1500 * 100;
    double vmin = 0, bal = 0;
    for (long k = 0; k < s->n; k++) {
      vmin = tl_min(vmin, s->v[v][k]);
      if (s->t[k] < 4.99) bal = tl_worst(bal, fabs(s->v[ke][k] + s->v[eb][k] + s->v[er][k] - ke0));
    }
    CHECK(vmin >= 0);
    CHECK(bal < 1e-6 * ke0);           /* KE0 = KE + E_brake + E_road through the stop */
    CHECK(ts_at(s, v, 3.0) == 0);      /* stopped within about 2.5 s */
    CHECK(ts_at(s, v, 7.9) == 0);      /* held against 4000 N */
    CHECK(ts_at(s, a, 6.0) == 0);
    CHECK_NEAR(ts_at(s, eb, 7.9), ts_at(s, eb, 3.0), 0); /* no work at rest */
    CHECK(ts_at(s, eb, 3.0) > 0.9 * ke0);
    CHECK(ts_last(s, v) > 0);          /* breakaway once the brakes release */
    CHECK_NEAR(ts_at(s, a, 8.02), (4000 - 100 - 2 * ts_at(s, v, 8.02) -
                                   0.4 * pow(ts_at(s, v, 8.02), 2)) / 1500, 1e-9);
  }
  ts_free(s);
}

/* ---- grade: E_grade = PE = m_static g dh, a = (F - m_s g sin th)/m_dyn -------------------- */

static void grade(void) {
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='20'/>"
      "<block name='F' type='constant'><param name='value' value='2500'/></block>"
      "<block name='gr' type='constant'><param name='value' value='0.06'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1650'/>"
      "<param name='m_static' value='1600'/><param name='v0' value='5'/></block>"
      "<wire from='F' to='veh.F'/><wire from='gr' to='veh.grade'/></diagram>";
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int v = ts_trace(s, "veh.v", 0), x = ts_trace(s, "veh.x", 0), eg = ts_trace(s, "veh.E_grade", 0),
      pe = ts_trace(s, "veh.PE", 0), ke = ts_trace(s, "veh.KE", 0);
  if (ts_run_ok(s)) {
    const double acc = (2500 - 1600 * G_N * sin(0.06)) / 1650;
    CHECK_NEAR(ts_last(s, v), 5 + acc * 20, 1e-9);
    const double dh = ts_last(s, x) * sin(0.06);
    CHECK_NEAR(ts_last(s, eg), 1600 * G_N * dh, 1e-6);
    CHECK_NEAR(ts_last(s, pe), ts_last(s, eg), 0);
    /* work of F = KE gained + E_grade */
    CHECK_NEAR(2500 * ts_last(s, x), ts_last(s, ke) - 0.5 * 1650 * 25 + ts_last(s, eg), 1e-6);
  }
  ts_free(s);
}

/* ---- physical road load: rho/2 Cd A v^2 + Crr m g ----------------------------------------- */

static void physical_roadload(void) {
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='0'/>"
      "<block name='F' type='constant'><param name='value' value='0'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/>"
      "<param name='roadload' value='physical'/><param name='Cd' value='0.3'/>"
      "<param name='area' value='2.2'/><param name='m_static' value='1400'/>"
      "<param name='v0' value='25'/></block><wire from='F' to='veh.F'/></diagram>";
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int a = ts_trace(s, "veh.a", 0);
  if (ts_run_ok(s)) {
    double Fr = 0.5 * 1.204 * 0.3 * 2.2 * 625 + 0.01 * 1400 * G_N;
    CHECK_NEAR(ts_last(s, a), -Fr / 1500, 1e-12);
  }
  ts_free(s);
}

/* ---- F_ext and m_ext (the road and mass effects) ----------------------------------------- */

static void external_force_mass(void) {
  /* constant force 3200 N, F_ext 200 N, m_eq 100 kg, m_ext 400 kg: a = 3000 / 2000;
   * E_ext = 200 x distance; KE = (1500 + 400) v^2 / 2 */
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='10'/>"
      "<block name='F' type='constant'><param name='value' value='3200'/></block>"
      "<block name='meq' type='constant'><param name='value' value='100'/></block>"
      "<block name='fe' type='constant'><param name='value' value='200'/></block>"
      "<block name='me' type='constant'><param name='value' value='400'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/></block>"
      "<wire from='F' to='veh.F'/><wire from='meq' to='veh.m_eq'/><wire from='fe' to='veh.F_ext'/>"
      "<wire from='me' to='veh.m_ext'/></diagram>";
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int v = ts_trace(s, "veh.v", 0), x = ts_trace(s, "veh.x", 0), a = ts_trace(s, "veh.a", 0),
      ke = ts_trace(s, "veh.KE", 0), ee = ts_trace(s, "veh.E_ext", 0);
  if (ts_run_ok(s)) {
    const double acc = 3000.0 / 2000;
    CHECK_NEAR(ts_last(s, v), acc * 10, 1e-9);
    CHECK_NEAR(ts_last(s, x), 0.5 * acc * 100, 1e-9);
    CHECK_NEAR(ts_last(s, a), acc, 1e-12);
    CHECK_NEAR(ts_last(s, ke), 0.5 * 1900 * 225, 1e-6);
    CHECK_NEAR(ts_last(s, ee), 200 * 75, 1e-6);
  }
  ts_free(s);
  /* at rest F_ext only resists: 300 N against F_ext 200 N breaks away at (300 - 200) / 1500;
   * F_ext -500 N with no tractive force does not start the vehicle */
  const char *rest =
      "<diagram format='1'><solver step='0.01' stop='2'/>"
      "<block name='F' type='constant'><param name='value' value='%s'/></block>"
      "<block name='fe' type='constant'><param name='value' value='%s'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/></block>"
      "<wire from='F' to='veh.F'/><wire from='fe' to='veh.F_ext'/></diagram>";
  char buf[1024];
  snprintf(buf, sizeof buf, rest, "300", "200");
  s = ts_load_ok(buf);
  if (!s) return;
  v = ts_trace(s, "veh.v", 0);
  if (ts_run_ok(s)) CHECK_NEAR(ts_last(s, v), 100.0 / 1500 * 2.0, 1e-9);
  ts_free(s);
  snprintf(buf, sizeof buf, rest, "100", "200");
  s = ts_load_ok(buf);
  if (!s) return;
  v = ts_trace(s, "veh.v", 0);
  ee = ts_trace(s, "veh.E_ext", 0);
  if (ts_run_ok(s)) CHECK(ts_last(s, v) == 0 && ts_last(s, ee) == 0);
  ts_free(s);
  snprintf(buf, sizeof buf, rest, "0", "-500");
  s = ts_load_ok(buf);
  if (!s) return;
  v = ts_trace(s, "veh.v", 0);
  if (ts_run_ok(s)) CHECK(ts_last(s, v) == 0);
  ts_free(s);
  /* energy: the force's work = KE gained + E_road + E_ext, with F_ext from the speed (no loop:
   * only a reads F_ext) and m_ext stepping 0 -> 300 kg at 5 s while moving (its kinetic
   * energy booked in E_ext), through a stop with the brakes */
  const char *bal =
      "<diagram format='1'><solver step='0.01' stop='25'/>"
      "<block name='F' type='step'><param name='time' value='10'/><param name='before' value='2500'/>"
      "<param name='after' value='0'/></block>"
      "<block name='Fb' type='step'><param name='time' value='12'/><param name='after' value='3000'/></block>"
      "<block name='k' type='gain'><param name='k' value='20'/></block>"
      "<block name='me' type='step'><param name='time' value='5'/><param name='after' value='300'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/>"
      "<param name='A' value='100'/><param name='B' value='2'/><param name='C' value='0.4'/></block>"
      "<block name='P' type='product'/><block name='W' type='integrator'/>"
      "<wire from='F' to='veh.F P.u1'/><wire from='Fb' to='veh.F_brake'/><wire from='veh.v' to='k P.u2'/>"
      "<wire from='k' to='veh.F_ext'/><wire from='me' to='veh.m_ext'/><wire from='P' to='W'/></diagram>";
  s = ts_load_ok(bal);
  if (!s) return;
  v = ts_trace(s, "veh.v", 0);
  ke = ts_trace(s, "veh.KE", 0);
  ee = ts_trace(s, "veh.E_ext", 0);
  int er = ts_trace(s, "veh.E_road", 0), eb = ts_trace(s, "veh.E_brake", 0), W = ts_trace(s, "W", 0);
  if (ts_run_ok(s)) {
    double worst = 0;
    for (long k = 0; k < s->n; k++)
      worst = tl_worst(worst, fabs(s->v[W][k] - s->v[ke][k] - s->v[er][k] - s->v[eb][k] - s->v[ee][k]));
    CHECK(worst < 1e-6 * ts_last(s, W));
    CHECK(ts_last(s, v) == 0 && ts_at(s, v, 10) > 10);
    CHECK(ts_last(s, ee) > 0);
    /* KE with the extra mass after 5 s */
    CHECK_NEAR(ts_at(s, ke, 8), 0.5 * 1800 * pow(ts_at(s, v, 8), 2), 1e-6);
  }
  ts_free(s);
  /* m_dyn + m_ext must stay > 0: a clear run-time error */
  snprintf(buf, sizeof buf,
           "<diagram format='1'><solver step='0.01' stop='1'/>"
           "<block name='F' type='constant'><param name='value' value='0'/></block>"
           "<block name='me' type='constant'><param name='value' value='-1500'/></block>"
           "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/></block>"
           "<wire from='F' to='veh.F'/><wire from='me' to='veh.m_ext'/></diagram>");
  s = ts_load_ok(buf);
  if (!s) return;
  CHECK(ts_run(s) != 0);
  CHECK_HAS(s->err.msg, "m_dyn + m_ext is 1500 + -1500 kg; it must be > 0");
  ts_free(s);
}

/* ---- tire: slip on the curve, the energy balance with an inertia, rolling resistance ------ */

/* source torque -> inertia (J) -> tire -> body */
static const char *tire_xml =
    "<diagram format='1'><solver step='0.01' stop='%s'/>"
    "<block name='Tq' type='%s'>%s</block>"
    "<block name='eng' type='inertia'><param name='J' value='%s'/></block>"
    "<block name='tire' type='tire'><param name='radius' value='0.33'/>"
    "<param name='mass' value='1600'/>%s</block>"
    "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1600'/>%s</block>"
    "<wire from='Tq' to='eng.T'/><wire from='eng.T' to='tire.T'/><wire from='eng.J' to='tire.J'/>"
    "<wire from='tire.w' to='eng.w'/><wire from='tire.F' to='veh.F'/>"
    "<wire from='tire.m_eq' to='veh.m_eq'/><wire from='veh.v' to='tire.v'/>%s</diagram>";

static void tire_slip(void) {
  /* constant wheel torque for F_n = 0.2: slip on the default curve between (1 %, 0.1637) and
   * (1.5 %, 0.2432) */
  char xml[4096];
  const double T = 0.2 * 1600 * G_N * 0.33;
  char tq[64];
  snprintf(tq, sizeof tq, "<param name='value' value='%.17g'/>", T);
  snprintf(xml, sizeof xml, tire_xml, "5", "constant", tq, "20", "", "<param name='v0' value='10'/>",
           "");
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int sl = ts_trace(s, "tire.slip", 0), w = ts_trace(s, "tire.w", 0), v = ts_trace(s, "veh.v", 0),
      F = ts_trace(s, "tire.F", 0), meq = ts_trace(s, "tire.m_eq", 0);
  if (ts_run_ok(s)) {
    const double s_ref = 0.01 + (0.2 - 0.1637) / (0.2432 - 0.1637) * 0.005;
    CHECK_NEAR(ts_last(s, sl), s_ref, 1e-9);              /* converged through the lag */
    CHECK_NEAR(ts_at(s, sl, 0.02), s_ref * (1 - exp(-1)), 2e-5 * s_ref * 100); /* tau 0.02 s */
    CHECK_NEAR(ts_last(s, w), ts_last(s, v) / 0.33 * (1 + ts_last(s, sl)), 1e-12);
    CHECK_NEAR(ts_last(s, F), T / 0.33, 1e-9);
    CHECK_NEAR(ts_last(s, meq), 20 * pow(1 + ts_last(s, sl), 2) / (0.33 * 0.33), 1e-9);
  }
  ts_free(s);
}

/* energy: source work = inertia KE gain + wheel KE + body KE gain + slip + rr + road */
static void tire_energy(void) {
  char xml[4096];
  snprintf(xml, sizeof xml, tire_xml, "22", "step",
           "<param name='time' value='12'/><param name='before' value='1800'/>"
           "<param name='after' value='-900'/>",
           "15",
           "<param name='Crr' value='0.008'/><param name='J_wheel' value='3'/>",
           "<param name='A' value='120'/><param name='B' value='3'/><param name='C' value='0.4'/>"
           "<param name='v0' value='2'/>",
           "");
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int W = ts_trace(s, "eng.E", 0), K1 = ts_trace(s, "eng.KE", 0), K2 = ts_trace(s, "tire.KE", 0),
      K3 = ts_trace(s, "veh.KE", 0), Es = ts_trace(s, "tire.E_slip", 0),
      Er = ts_trace(s, "tire.E_rr", 0), Ed = ts_trace(s, "veh.E_road", 0),
      Eb = ts_trace(s, "veh.E_brake", 0), sl = ts_trace(s, "tire.slip", 0),
      w = ts_trace(s, "tire.w", 0), v = ts_trace(s, "veh.v", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  double worst = 0, wmax = 0, smin = 0, smax = 0;
  const double e0 = s->v[K1][0] + s->v[K2][0] + s->v[K3][0];
  for (long k = 0; k < s->n; k++) {
    double stored = s->v[K1][k] + s->v[K2][k] + s->v[K3][k] - e0;
    double losses = s->v[Es][k] + s->v[Er][k] + s->v[Ed][k] + s->v[Eb][k];
    worst = tl_worst(worst, fabs(s->v[W][k] - stored - losses));
    wmax = tl_worst(wmax, fabs(s->v[W][k]));
    smin = tl_min(smin, s->v[sl][k]);
    smax = tl_max(smax, s->v[sl][k]);
  }
  /* the audit closes, slip included (to RK4's accuracy on the slip lag: the torque reversal at
   * 12 s moves the slip by 3 % within a few steps; about 0.15 J of 1.3 MJ) */
  CHECK(worst < 1e-6 * wmax);
  CHECK(smax > 0.005 && smin < -0.002); /* driving and braking slip both exercised */
  CHECK(ts_last(s, Es) > 0 && ts_last(s, Er) > 0);
  /* the slip loss is the integral of (T/r) v slip (here by the trapezoid rule) */
  double direct = 0;
  for (long k = 1; k < s->n; k++) {
    double T0 = s->t[k - 1] < 12 ? 1800 : -900;
    direct += 0.5 * (s->v[v][k] * s->v[sl][k] + s->v[v][k - 1] * s->v[sl][k - 1]) * T0 / 0.33 *
              (s->t[k] - s->t[k - 1]);
  }
  CHECK(fabs(ts_last(s, Es) - direct) < 1e-3 * direct);
  CHECK(ts_last(s, v) > 10 && ts_last(s, w) < ts_last(s, v) / 0.33); /* braking slip */
  ts_free(s);
}

/* slip_gain (the tire_slip effect): the curve's slip times 1 + slip_gain, latched at major
 * steps; below -1 it counts as -1 (no slip); the audit closes through a change of the gain */
static void tire_slip_gain(void) {
  char xml[4096];
  const double T = 0.2 * 1600 * G_N * 0.33, s_ref = 0.01 + (0.2 - 0.1637) / (0.2432 - 0.1637) * 0.005;
  char tq[64];
  snprintf(tq, sizeof tq, "<param name='value' value='%.17g'/>", T);
  const char *gains[] = {"1", "-0.5", "-3"};
  const double mult[] = {2, 0.5, 0};
  for (int i = 0; i < 3; i++) {
    char extra[256];
    snprintf(extra, sizeof extra,
             "<block name='g' type='constant'><param name='value' value='%s'/></block>"
             "<wire from='g' to='tire.slip_gain'/>", gains[i]);
    snprintf(xml, sizeof xml, tire_xml, "5", "constant", tq, "20", "",
             "<param name='v0' value='10'/>", extra);
    ts_sim *s = ts_load_ok(xml);
    if (!s) return;
    int sl = ts_trace(s, "tire.slip", 0), w = ts_trace(s, "tire.w", 0), v = ts_trace(s, "veh.v", 0);
    if (ts_run_ok(s)) {
      CHECK_NEAR(ts_last(s, sl), mult[i] * s_ref, 1e-9);
      CHECK_NEAR(ts_last(s, w), ts_last(s, v) / 0.33 * (1 + ts_last(s, sl)), 1e-12);
    }
    ts_free(s);
  }
  /* the gain steps from 0 to 1 at 6 s in the energy run: source work = kinetic energies
   * gained + slip + rolling resistance + road + brakes */
  snprintf(xml, sizeof xml, tire_xml, "22", "step",
           "<param name='time' value='12'/><param name='before' value='1800'/>"
           "<param name='after' value='-900'/>",
           "15", "<param name='Crr' value='0.008'/><param name='J_wheel' value='3'/>",
           "<param name='A' value='120'/><param name='B' value='3'/><param name='C' value='0.4'/>"
           "<param name='v0' value='2'/>",
           "<block name='g' type='step'><param name='time' value='6'/><param name='after' value='1'/>"
           "</block><wire from='g' to='tire.slip_gain'/>");
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int W = ts_trace(s, "eng.E", 0), K1 = ts_trace(s, "eng.KE", 0), K2 = ts_trace(s, "tire.KE", 0),
      K3 = ts_trace(s, "veh.KE", 0), Es = ts_trace(s, "tire.E_slip", 0),
      Er = ts_trace(s, "tire.E_rr", 0), Ed = ts_trace(s, "veh.E_road", 0),
      Eb = ts_trace(s, "veh.E_brake", 0), sl = ts_trace(s, "tire.slip", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  double worst = 0, wmax = 0;
  const double e0 = s->v[K1][0] + s->v[K2][0] + s->v[K3][0];
  for (long k = 0; k < s->n; k++) {
    double stored = s->v[K1][k] + s->v[K2][k] + s->v[K3][k] - e0;
    double losses = s->v[Es][k] + s->v[Er][k] + s->v[Ed][k] + s->v[Eb][k];
    worst = tl_worst(worst, fabs(s->v[W][k] - stored - losses));
    wmax = tl_worst(wmax, fabs(s->v[W][k]));
  }
  CHECK(worst < 1e-6 * wmax);
  /* the slip doubles at the same wheel force (a slow speed change: the normalised force is the
   * same before and after 6 s) */
  CHECK_NEAR(ts_at(s, sl, 7.0), 2 * ts_at(s, sl, 5.9), 1e-6);
  ts_free(s);
}

/* the inertia coupled to the tire jumps when a clutch locks; the audit still closes */
static void tire_inertia_jump(void) {
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='8'/>"
      "<block name='Tq' type='constant'><param name='value' value='600'/></block>"
      "<block name='cap' type='step'><param name='time' value='1'/><param name='before' value='300'/>"
      "<param name='after' value='2000'/></block>"
      "<block name='eng' type='inertia'><param name='J' value='20'/></block>"
      "<block name='cl' type='clutch'><param name='w0' value='0'/></block>"
      "<block name='shaft' type='inertia'><param name='J' value='10'/></block>"
      "<block name='tire' type='tire'><param name='radius' value='0.33'/>"
      "<param name='mass' value='1600'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1600'/>"
      "<param name='A' value='150'/><param name='v0' value='6'/></block>"
      "<wire from='Tq' to='eng.T'/><wire from='eng.T' to='cl.T'/><wire from='eng.J' to='cl.J'/>"
      "<wire from='cap' to='cl.cap'/><wire from='cl.w' to='eng.w'/>"
      "<wire from='cl.T' to='shaft.T'/><wire from='cl.J' to='shaft.J'/><wire from='shaft.w' to='cl.w'/>"
      "<wire from='shaft.T' to='tire.T'/><wire from='shaft.J' to='tire.J'/>"
      "<wire from='tire.w' to='shaft.w'/><wire from='tire.F' to='veh.F'/>"
      "<wire from='tire.m_eq' to='veh.m_eq'/><wire from='veh.v' to='tire.v'/></diagram>";
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int W = ts_trace(s, "eng.E", 0), K1 = ts_trace(s, "eng.KE", 0), K2 = ts_trace(s, "shaft.KE", 0),
      K3 = ts_trace(s, "veh.KE", 0), Es = ts_trace(s, "tire.E_slip", 0),
      Ec = ts_trace(s, "cl.E", 0), Ed = ts_trace(s, "veh.E_road", 0),
      lk = ts_trace(s, "cl.locked", 0), J = ts_trace(s, "tire.m_eq", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  double worst = 0, wmax = 0;
  const double e0 = s->v[K1][0] + s->v[K2][0] + s->v[K3][0];
  for (long k = 0; k < s->n; k++) {
    double stored = s->v[K1][k] + s->v[K2][k] + s->v[K3][k] - e0;
    worst = tl_worst(worst, fabs(s->v[W][k] - stored - s->v[Es][k] - s->v[Ec][k] - s->v[Ed][k]));
    wmax = tl_worst(wmax, fabs(s->v[W][k]));
  }
  CHECK(ts_at(s, lk, 0.1) == 0 && ts_last(s, lk) == 1); /* it does lock */
  CHECK(ts_last(s, J) > ts_at(s, J, 0.1));              /* so the inertia at the tire jumps */
  CHECK(worst < 1e-7 * wmax);
  ts_free(s);
}

/* a curve from a CSV (slip in %), and use_slip false */
static void tire_curve_file(void) {
  char dir[] = "/tmp/tvehXXXXXX";
  if (!mkdtemp(dir)) return;
  char path[256];
  snprintf(path, sizeof path, "%s/curve.csv", dir);
  FILE *f = fopen(path, "w");
  fputs("# a linear test curve\nslip[%],force\n-10,-1\n0,0\n10,1\n", f);
  fclose(f);
  const double T = 0.3 * 1600 * G_N * 0.33;
  char xml[4096], tp[128];
  snprintf(tp, sizeof tp, "<param name='curve_file' value='curve.csv'/>");
  char tq[64];
  snprintf(tq, sizeof tq, "<param name='value' value='%.17g'/>", T);
  snprintf(xml, sizeof xml, tire_xml, "2", "constant", tq, "1", tp, "<param name='v0' value='10'/>", "");
  ts_sim *s = ts_load_in(dir, xml, NULL);
  CHECK(s != NULL);
  if (s) {
    int sl = ts_trace(s, "tire.slip", 0);
    if (ts_run_ok(s)) CHECK_NEAR(ts_last(s, sl), 0.03, 1e-9);
    ts_free(s);
  } else {
    fprintf(stderr, "%s\n", ts_last_error);
  }
  snprintf(xml, sizeof xml, tire_xml, "2", "constant", tq, "1", "<param name='use_slip' value='false'/>",
           "<param name='v0' value='10'/>", "");
  s = ts_load_ok(xml);
  if (s) {
    int sl = ts_trace(s, "tire.slip", 0), Es = ts_trace(s, "tire.E_slip", 0);
    if (ts_run_ok(s)) CHECK(ts_last(s, sl) == 0 && ts_last(s, Es) == 0);
    ts_free(s);
  }
  unlink(path);
  rmdir(dir);
}

/* ---- brake: pedal x a_max x mass, clipped ------------------------------------------------- */

static double brake_force(const char *pedal, const char *params) {
  char xml[1024];
  snprintf(xml, sizeof xml,
           "<diagram format='1'><solver stop='0'/>"
           "<block name='p' type='constant'><param name='value' value='%s'/></block>"
           "<block name='b' type='brake'><param name='mass' value='1500'/>%s</block>"
           "<wire from='p' to='b'/></diagram>", pedal, params);
  ts_sim *s = ts_load_ok(xml);
  if (!s) return NAN;
  int f = ts_trace(s, "b", 0);
  double r = ts_run_ok(s) ? ts_last(s, f) : NAN;
  ts_free(s);
  return r;
}

static void brake(void) {
  CHECK_NEAR(brake_force("0.5", ""), 0.5 * G_N * 1500, 1e-9);
  CHECK_NEAR(brake_force("1.7", ""), G_N * 1500, 1e-9);
  CHECK_NEAR(brake_force("-0.2", ""), 0, 0);
  CHECK_NEAR(brake_force("0.25", "<param name='a_max' value='0.3' unit='gn'/>"),
             0.25 * 0.3 * G_N * 1500, 1e-9);
}

/* ---- parameter errors --------------------------------------------------------------------- */

#define BODY(params)                                                                    \
  "<diagram format='1'><block name='F' type='constant'><param name='value' value='0'/></block>"                              \
  "<block name='veh' type='vehicle_body'>" params "</block><wire from='F' to='veh.F'/></diagram>"
#define TIRE(params)                                                                    \
  "<diagram format='1'><block name='T' type='constant'><param name='value' value='0'/></block><block name='v' type='constant'><param name='value' value='0'/></block>" \
  "<block name='t' type='tire'>" params "</block><wire from='T' to='t.T'/>"             \
  "<wire from='v' to='t.v'/></diagram>"

static void errors(void) {
  CHECK_HAS(ts_error(BODY("")), "missing required parameter 'm_dyn'");
  CHECK_HAS(ts_error(BODY("<param name='m_dyn' value='0'/>")), "parameter 'm_dyn': must be > 0");
  CHECK_HAS(ts_error(BODY("<param name='m_dyn' value='1500'/><param name='A' value='-3'/>")),
            "parameter 'A': must be >= 0");
  CHECK_HAS(ts_error(BODY("<param name='m_dyn' value='1500'/><param name='Cd' value='0.3'/>")),
            "parameter 'Cd': is not used with roadload 'abc'");
  CHECK_HAS(ts_error(BODY("<param name='m_dyn' value='1500'/><param name='roadload' value='physical'/>"
                          "<param name='B' value='1'/>")),
            "parameter 'B': is not used with roadload 'physical'");
  CHECK_HAS(ts_error(BODY("<param name='m_dyn' value='1500'/><param name='A' value='3' unit='kg'/>")),
            "does not fit");
  CHECK_HAS(ts_error(BODY("<param name='m_dyn' value='1500'/><param name='v0' value='-1'/>")),
            "parameter 'v0': must be >= 0");
  CHECK_HAS(ts_error(TIRE("<param name='mass' value='1500'/>")), "missing required parameter 'radius'");
  CHECK_HAS(ts_error(TIRE("<param name='radius' value='0'/><param name='mass' value='1500'/>")),
            "parameter 'radius': must be > 0");
  CHECK_HAS(ts_error(TIRE("<param name='radius' value='0.3'/><param name='mass' value='1500'/>"
                          "<param name='curve_slip' value='[0 0.1 0.2]'/>"
                          "<param name='curve_force' value='[0 1]'/>")),
            "parameter 'curve_force': 2 values for 3 slip points");
  CHECK_HAS(ts_error(TIRE("<param name='radius' value='0.3'/><param name='mass' value='1500'/>"
                          "<param name='curve_slip' value='[0 0.1 0.2]'/>"
                          "<param name='curve_force' value='[0 1 0.9]'/>")),
            "strictly increasing");
  CHECK_HAS(ts_error(TIRE("<param name='radius' value='0.3'/><param name='mass' value='1500'/>"
                          "<param name='tau_slip' value='0'/>")),
            "parameter 'tau_slip': must be > 0");
  CHECK_HAS(ts_error("<diagram format='1'><block name='p' type='constant'><param name='value' value='0'/></block>"
                     "<block name='b' type='brake'><param name='mass' value='1500'/>"
                     "<param name='a_max' value='0'/></block><wire from='p' to='b'/></diagram>"),
            "parameter 'a_max': must be > 0");
  /* a run-time error: the total mass must be positive */
  const char *neg =
      "<diagram format='1'><solver stop='1'/><block name='F' type='constant'><param name='value' value='0'/></block>"
      "<block name='m' type='constant'><param name='value' value='-2000'/></block>"
      "<block name='veh' type='vehicle_body'><param name='m_dyn' value='1500'/></block>"
      "<wire from='F' to='veh.F'/><wire from='m' to='veh.m_eq'/></diagram>";
  ts_sim *s = ts_load_ok(neg);
  if (s) {
    CHECK(ts_run(s) != 0);
    CHECK_HAS(s->err.msg, "total mass m_dyn + m_eq + m_ext is -500 kg");
    ts_free(s);
  }
}

/* ---- a whole cycle: driver, brake, tire and body on the UDDS ----------------------------- */

/* A stand-in powertrain: wheel torque = accel x 3000 N*m through a 6 kg*m^2 inertia (the
 * engine and gearbox blocks are elsewhere); the MPW_LRL exemplar of the paper's Table 4 (ETW
 * 3626 lb, A 32.27 lbf, B 0.0754 lbf/mph, C 0.01993 lbf/mph^2). */
static void udds(void) {
  const char *top = getenv("top_srcdir");
  char xml[8192];
  snprintf(xml, sizeof xml,
           "<diagram format='1'><solver step='0.01' stop='1369'/>"
           "<param name='etw' value='3626' unit='lb'/>"
           "<block name='cyc' type='timeseries'><param name='file' value='%s/data/cycles/udds_mph.csv'/>"
           "<param name='columns' value='speed'/></block>"
           "<block name='ahead' type='timeseries'><param name='file' value='%s/data/cycles/udds_mph.csv'/>"
           "<param name='columns' value='speed'/><param name='offset' value='-0.25'/></block>"
           "<block name='drv' type='driver'/>"
           "<block name='pt' type='gain'><param name='k' value='3000'/></block>"
           "<block name='eng' type='inertia'><param name='J' value='6'/></block>"
           "<block name='brk' type='brake'><param name='mass' ref='etw'/></block>"
           "<block name='tire' type='tire'><param name='radius' value='0.33'/><param name='mass' ref='etw'/></block>"
           "<block name='veh' type='vehicle_body'><param name='m_dyn' ref='etw'/>"
           "<param name='A' value='32.27' unit='lbf'/><param name='B' value='0.0754' unit='lbf/mph'/>"
           "<param name='C' value='0.01993' unit='lbf/mph^2'/></block>"
           "<wire from='ahead.speed' to='drv.v_ahead'/><wire from='veh.v' to='drv.v tire.v'/>"
           "<wire from='drv.accel' to='pt'/><wire from='pt' to='eng.T'/><wire from='drv.brake' to='brk'/>"
           "<wire from='eng.T' to='tire.T'/><wire from='eng.J' to='tire.J'/><wire from='tire.w' to='eng.w'/>"
           "<wire from='tire.F' to='veh.F'/><wire from='tire.m_eq' to='veh.m_eq'/>"
           "<wire from='brk' to='veh.F_brake'/></diagram>",
           top && *top ? top : ".", top && *top ? top : ".");
  ts_sim *s = ts_load_ok(xml);
  if (!s) return;
  int v = ts_trace(s, "veh.v", 0), c = ts_trace(s, "cyc.speed", 0), W = ts_trace(s, "eng.E", 0),
      K1 = ts_trace(s, "eng.KE", 0), K2 = ts_trace(s, "veh.KE", 0), Es = ts_trace(s, "tire.E_slip", 0),
      Er = ts_trace(s, "veh.E_road", 0), Eb = ts_trace(s, "veh.E_brake", 0), x = ts_trace(s, "veh.x", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  double worst = 0, bal = 0, vmin = 0;
  for (long k = 0; k < s->n; k++) {
    worst = tl_worst(worst, fabs(s->v[v][k] - s->v[c][k]));
    vmin = tl_min(vmin, s->v[v][k]);
    bal = tl_worst(bal, fabs(s->v[W][k] - s->v[K1][k] - s->v[K2][k] - s->v[Es][k] - s->v[Er][k] -
                         s->v[Eb][k]));
  }
  CHECK(worst < 2 * MPH); /* the test procedures' speed tolerance */
  CHECK(vmin >= 0);
  CHECK(bal < 1e-5 * ts_last(s, W)); /* the audit closes over the whole cycle */
  CHECK(ts_last(s, Es) > 0.002 * ts_last(s, W) && ts_last(s, Es) < 0.03 * ts_last(s, W));
  CHECK(ts_last(s, Eb) > 0.1 * ts_last(s, W)); /* the UDDS brakes a lot */
  CHECK_NEAR(ts_last(s, x) / 1609.344, 7.45, 0.05); /* UDDS: 7.45 mi */
  fprintf(stderr, "udds: worst speed error %.3f mph, wheel work %.1f kJ, road %.1f, brakes %.1f, "
          "slip %.2f, balance %.3g J\n", worst / MPH, ts_last(s, W) / 1e3, ts_last(s, Er) / 1e3,
          ts_last(s, Eb) / 1e3, ts_last(s, Es) / 1e3, bal);
  ts_free(s);
}

int main(void) {
  coastdown();
  constant_force();
  standstill();
  grade();
  physical_roadload();
  external_force_mass();
  tire_slip();
  tire_energy();
  tire_slip_gain();
  tire_inertia_jump();
  tire_curve_file();
  brake();
  udds();
  errors();
  return tl_done("test_vehicle");
}
