/* test_transmission.c: torque_converter, gearbox and final_drive against hand-computed values
 * (stall, coupling point, overrun, lockup, ratios, loss maps, efficiencies), shifts and the
 * energy balance of whole drivelines, and the load errors of bad parameters. */
#include "testlib.h"
#include "testsim.h"

#define RPM (M_PI / 30)

static char tc_csv[512]; /* the ADVISOR converter curve in data/transmissions */

/* "... %s ..." with s substituted (the converter curve's absolute path, usually) */
static const char *fmt(const char *xml, const char *s) {
  static char buf[16384];
  snprintf(buf, sizeof buf, xml, s);
  return buf;
}

static ts_sim *load(const char *xml) {
  ts_sim *s = ts_load(xml);
  if (!s) fprintf(stderr, "load failed: %s\n", ts_last_error);
  return s;
}

static int run(ts_sim *s) {
  int rc = ts_run(s);
  if (rc) fprintf(stderr, "run failed: %s\n", s->err.msg);
  return rc;
}

/* The error loading xml (with %s for the curve file), "" if it loads. */
static const char *load_error(const char *xml) { return ts_error(fmt(xml, tc_csv)); }

/* ---- torque converter ---------------------------------------------------------------------- */

/* An engine-like inertia driven by a constant torque into the converter, whose turbine is held
 * at a constant speed (a stalled or a constant-speed output). */
static const char *tc_held =
    "<diagram format='1'><solver type='rk4' step='0.01' stop='%s'/>"
    "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
    "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
    "<block name='wt' type='constant'><param name='value' value='%s'/></block>"
    "<block name='off' type='constant'><param name='value' value='0'/></block>"
    "<block name='tc' type='torque_converter'><param name='file' value='%s'/>"
    "<param name='w0' value='%s'/>%s</block>"
    "<wire from='Te' to='eng.T'/><wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/>"
    "<wire from='tc.w' to='eng.w'/><wire from='wt' to='tc.w'/><wire from='off' to='tc.lock'/>"
    "</diagram>";

static ts_sim *tc_held_load(const char *stop, const char *T, const char *wt, const char *w0,
                            const char *extra) {
  static char buf[8192];
  snprintf(buf, sizeof buf, tc_held, stop, T, wt, tc_csv, w0, extra);
  return load(buf);
}

static void tc_stall(void) {
  /* turbine held at 0: pump torque (w/K(0))^2, turbine torque TR(0) times that; the pump
   * settles at the stall speed K(0) sqrt(T). ADVISOR curve: TR(0) = 2.00, K(0) = 144.4 */
  ts_sim *s = tc_held_load("5", "150", "0", "50", "");
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "tc.T", 0), w = ts_trace(s, "tc.w", 0), sr = ts_trace(s, "tc.SR", 0),
      Ef = ts_trace(s, "tc.E_fluid", 0), W = ts_trace(s, "eng.E", 0),
      KE = ts_trace(s, "eng.KE", 0);
  CHECK(run(s) == 0);
  const double K0 = 144.4 * RPM;
  double worst = 0, bal = 0;
  for (long i = 0; i < s->n; i++) {
    const double Tp = pow(s->v[w][i] / K0, 2);
    worst = tl_worst(worst, fabs(s->v[T][i] - 2.0 * Tp) / (2.0 * Tp));
    bal = tl_worst(bal, fabs(s->v[W][i] - (s->v[KE][i] - s->v[KE][0]) - s->v[Ef][i]));
  }
  CHECK(worst < 1e-12);
  CHECK(ts_last(s, sr) == 0);
  CHECK_NEAR(ts_last(s, w), K0 * sqrt(150), 1e-9 * K0 * sqrt(150));
  CHECK_NEAR(ts_last(s, T), 300, 1e-9);
  CHECK(bal < 1e-8 * ts_last(s, W)); /* the engine's work all goes to the fluid at stall */
  ts_free(s);

  /* the paper's fleet rule: K from a stall speed of 3250 rpm at 1.15 x engine max torque,
   * stall torque ratio 2.2. For T_max = 142.8 N*m this is K = 253.6, the value ALPHA's RSE runs
   * use for that engine (shared data, alpha_rse_trx10_driveline_params.csv) */
  s = tc_held_load("5", "1.15*142.8", "0", "200",
                   "<param name='k_stall' value='3250/sqrt(1.15*142.8)'/>"
                   "<param name='tr_stall' value='2.2'/>");
  CHECK(s != NULL);
  if (!s) return;
  w = ts_trace(s, "tc.w", 0);
  T = ts_trace(s, "tc.T", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, w), 3250 * RPM, 1e-7);
  CHECK_NEAR(ts_last(s, T), 2.2 * 1.15 * 142.8, 1e-9 * 361);
  CHECK_NEAR(3250 / sqrt(1.15 * 142.8), 253.6, 0.05);
  ts_free(s);
}

static void tc_vectors_and_pump_loss(void) {
  /* curves as vectors: TR 2.1 and K 150 at stall; locked with a pump loss map over speed and
   * line pressure: 2 N*m at rest, +4 per 100 rad/s, +1 per bar, at 100 rad/s and 2 bar 8 N*m */
  const char *xml =
      "<diagram format='1'><solver type='rk4' step='0.01' stop='%s'/>"
      "<block name='Te' type='constant'><param name='value' value='100'/></block>"
      "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
      "<block name='wt' type='constant'><param name='value' value='%s'/></block>"
      "<block name='lk' type='constant'><param name='value' value='%s'/></block>"
      "<block name='p' type='constant'><param name='value' value='2[bar]'/></block>"
      "<block name='tc' type='torque_converter'><param name='sr' value='[0 0.5 0.9 1]'/>"
      "<param name='tr' value='[2.1 1.5 1 1]'/><param name='k' value='[150 170 230 300]'/>"
      "<param name='locked0' value='%s'/><param name='w0' value='150'/>"
      "<param name='pump_loss_speed' value='[0 100]'/>"
      "<param name='pump_loss_pressure' value='[0 1e5]'/>"
      "<param name='pump_loss' value='[2 3; 6 7]'/></block>"
      "<wire from='Te' to='eng.T'/><wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/>"
      "<wire from='tc.w' to='eng.w'/><wire from='wt' to='tc.w'/><wire from='lk' to='tc.lock'/>"
      "<wire from='p' to='tc.p_line'/></diagram>";
  char buf[4096];
  /* stall, open: the pump settles where the fluid torque and the pump loss take the 100 N*m;
   * the pressure axis holds beyond 1 bar, so the loss is 3 + 4 w / 100 */
  snprintf(buf, sizeof buf, xml, "5", "0", "0", "false");
  ts_sim *s = load(buf);
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "tc.T", 0), w = ts_trace(s, "tc.w", 0), Ep = ts_trace(s, "tc.E_pump", 0);
  CHECK(run(s) == 0);
  const double K0 = 150 * RPM, wp = ts_last(s, w), Tl = 3 + 4 * fmin(wp, 100) / 100;
  CHECK_NEAR(ts_last(s, T), 2.1 * pow(wp / K0, 2), 1e-9);
  CHECK_NEAR(pow(wp / K0, 2) + Tl, 100, 1e-6);
  CHECK(ts_last(s, Ep) > 0);
  ts_free(s);
  /* locked at 100 rad/s: (100 - 7) x 98 % */
  snprintf(buf, sizeof buf, xml, "1", "100", "1", "true");
  s = load(buf);
  CHECK(s != NULL);
  if (!s) return;
  T = ts_trace(s, "tc.T", 0);
  Ep = ts_trace(s, "tc.E_pump", 0);
  int El = ts_trace(s, "tc.E_lockup", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, T), (100 - 7) * 0.98, 1e-12);
  CHECK_NEAR(ts_last(s, Ep), 7 * 100, 1e-9);              /* 1 s at 700 W */
  CHECK_NEAR(ts_last(s, El), 93 * 0.02 * 100, 1e-9);      /* the lockup efficiency loss */
  ts_free(s);
}

static void tc_coupling_and_overrun(void) {
  /* coupling point of the ADVISOR curve: SR 0.90, TR 1.00, K 227.2. With 100 N*m in and the
   * turbine held at 0.9 x 227.2 x sqrt(100) rpm, the pump settles at 2272 rpm: SR = 0.9 and
   * the turbine torque equals the pump torque, 100 N*m */
  ts_sim *s = tc_held_load("10", "100", "0.9*2272[rpm]", "2200[rpm]", "");
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "tc.T", 0), sr = ts_trace(s, "tc.SR", 0), w = ts_trace(s, "tc.w", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, sr), 0.9, 1e-9);
  CHECK_NEAR(ts_last(s, T), 100, 1e-7);
  CHECK_NEAR(ts_last(s, w), 2272 * RPM, 1e-6);
  ts_free(s);

  /* overrun: -20 N*m (engine braking) with the turbine held at 2000 rpm. Mirrored curve: the
   * turbine drives the pump at s = w_p / w_t, with the capacity tapering from K(0.95) = 304.4
   * to 0 at s = 1: (2000/304.4)^2 (1 - s) / 0.05 = 20, so s = 1 - 0.05 x 20 / (2000/304.4)^2
   * and both torques are -20 N*m (TR = 1) */
  s = tc_held_load("10", "-20", "2000[rpm]", "1950[rpm]", "");
  CHECK(s != NULL);
  if (!s) return;
  T = ts_trace(s, "tc.T", 0);
  sr = ts_trace(s, "tc.SR", 0);
  int Ef = ts_trace(s, "tc.E_fluid", 0);
  CHECK(run(s) == 0);
  const double c = pow(2000 / 304.4, 2), sm = 1 - 0.05 * 20 / c;
  CHECK_NEAR(ts_last(s, sr), 1 / sm, 1e-9);
  CHECK_NEAR(ts_last(s, T), -20, 1e-7);
  int mono = 1;
  for (long i = 1; i < s->n; i++) mono &= s->v[Ef][i] >= s->v[Ef][i - 1] - 1e-12;
  CHECK(mono); /* the fluid loss is never negative, also in overrun */
  CHECK(ts_last(s, Ef) > 0);
  ts_free(s);
}

/* engine-like inertia -> converter -> vehicle-like load with linear drag; lock at 2 s, release
 * at 5 s; pump loss 2 N*m at rest rising to 8 N*m at 600 rad/s. The sums give the audit. */
static const char *tc_vehicle =
    "<diagram format='1'><solver type='rk4' step='0.01' stop='7'/>"
    "<block name='Te' type='constant'><param name='value' value='120'/></block>"
    "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
    "<block name='clock' type='clock'/>"
    "<block name='cmd' type='lookup'><param name='bp1' value='[0 2 5]'/>"
    "<param name='table' value='[0 1 0]'/><param name='method' value='previous'/></block>"
    "<block name='tc' type='torque_converter'><param name='file' value='%s'/>"
    "<param name='J_pump' value='0.05'/><param name='J_turbine' value='0.03'/>"
    "<param name='w0' value='80'/><param name='lockup_ramp' value='0.2'/>"
    "<param name='pump_loss_speed' value='[0 600]'/><param name='pump_loss' value='[2 8]'/>"
    "</block>"
    "<block name='drag' type='gain'><param name='k' value='0.5'/></block>"
    "<block name='veh' type='rotating_load'><param name='J' value='8'/></block>"
    "<block name='KE' type='sum'><param name='signs' value='+++'/></block>"
    "<block name='loss' type='sum'><param name='signs' value='++++'/></block>"
    "<wire from='Te' to='eng.T'/><wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/>"
    "<wire from='tc.w' to='eng.w'/><wire from='clock' to='cmd'/><wire from='cmd' to='tc.lock'/>"
    "<wire from='tc.T' to='veh.T'/><wire from='tc.J' to='veh.J'/>"
    "<wire from='veh.w' to='tc.w drag'/><wire from='drag' to='veh.T_load'/>"
    "<wire from='eng.KE' to='KE.u1'/><wire from='tc.KE' to='KE.u2'/><wire from='veh.KE' to='KE.u3'/>"
    "<wire from='tc.E_fluid' to='loss.u1'/><wire from='tc.E_lockup' to='loss.u2'/>"
    "<wire from='tc.E_pump' to='loss.u3'/><wire from='veh.E' to='loss.u4'/>"
    "</diagram>";

static void tc_lockup(void) {
  ts_sim *s = load(fmt(tc_vehicle, tc_csv));
  CHECK(s != NULL);
  if (!s) return;
  int lk = ts_trace(s, "tc.locked", 0), wp = ts_trace(s, "tc.w", 0), wt = ts_trace(s, "veh.w", 0),
      T = ts_trace(s, "tc.T", 0), El = ts_trace(s, "tc.E_lockup", 0),
      Ef = ts_trace(s, "tc.E_fluid", 0), W = ts_trace(s, "eng.E", 0), KE = ts_trace(s, "KE", 0),
      L = ts_trace(s, "loss", 0), sr = ts_trace(s, "tc.SR", 0);
  CHECK(run(s) == 0);
  double t_lock = -1, t_unlock = -1;
  for (long i = 1; i < s->n; i++) {
    if (s->v[lk][i] == 1 && s->v[lk][i - 1] == 0) t_lock = s->t[i];
    if (s->v[lk][i] == 0 && s->v[lk][i - 1] == 1) t_unlock = s->t[i];
  }
  CHECK(t_lock > 2.0 && t_lock < 2.5); /* slips while the capacity ramps in, then locks */
  CHECK_NEAR(t_unlock, 5.01, 1e-9);    /* released at the first step after lock = 0 */
  /* locked: one speed; torque (120 - pump loss) x 98 % */
  const double w4 = ts_at(s, wt, 4.0);
  CHECK_NEAR(ts_at(s, wp, 4.0), w4, 1e-12);
  CHECK_NEAR(ts_at(s, T, 4.0), (120 - (2 + 6 * w4 / 600)) * 0.98, 1e-9);
  CHECK(ts_at(s, sr, 4.0) == 1);
  CHECK_NEAR(ts_at(s, Ef, 4.5), ts_at(s, Ef, 3.5), 1e-9); /* no fluid loss while locked */
  CHECK(ts_at(s, El, 2.0) == 0 && ts_at(s, El, 3.0) > 0);
  CHECK(ts_at(s, El, 4.5) > ts_at(s, El, 3.5)); /* the lockup efficiency loss */
  CHECK(ts_at(s, wp, 6.0) > ts_at(s, wt, 6.0) + 10); /* slips again after the release */
  /* energy: engine work = kinetic energy gained + every loss */
  double worst = 0;
  for (long i = 0; i < s->n; i++)
    worst = tl_worst(worst, fabs(s->v[W][i] - (s->v[KE][i] - s->v[KE][0]) - s->v[L][i]));
  CHECK(worst < 1e-6 * ts_last(s, W));
  ts_free(s);
}


/* Effect attach points. slip: controlled slip of the locked clutch (the tc_vehicle run with
 * lockup efficiency 1 and no pump loss, slip 30 rpm from 3 s): the pump runs 30 rpm above the
 * turbine, the torque passes unchanged, E_lockup grows by T x slip x t, the audit closes
 * through the pump-speed jump, and the release at 5 s starts the pump from turbine + slip. */
static const char *tc_slip_xml =
    "<diagram format='1'><solver type='rk4' step='0.01' stop='6'/>"
    "<block name='Te' type='constant'><param name='value' value='120'/></block>"
    "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
    "<block name='clock' type='clock'/>"
    "<block name='cmd' type='lookup'><param name='bp1' value='[0 2 5]'/>"
    "<param name='table' value='[0 1 0]'/><param name='method' value='previous'/></block>"
    "<block name='sl' type='step'><param name='time' value='3'/><param name='before' value='0'/>"
    "<param name='after' value='%s'/></block>"
    "<block name='tc' type='torque_converter'><param name='file' value='%s'/>"
    "<param name='J_pump' value='0.05'/><param name='J_turbine' value='0.03'/>"
    "<param name='w0' value='80'/><param name='lockup_ramp' value='0.2'/>"
    "<param name='lockup_efficiency' value='1'/></block>"
    "<block name='drag' type='gain'><param name='k' value='0.5'/></block>"
    "<block name='veh' type='rotating_load'><param name='J' value='8'/></block>"
    "<block name='KE' type='sum'><param name='signs' value='+++'/></block>"
    "<block name='loss' type='sum'><param name='signs' value='++++'/></block>"
    "<wire from='Te' to='eng.T'/><wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/>"
    "<wire from='tc.w' to='eng.w'/><wire from='clock' to='cmd'/><wire from='cmd' to='tc.lock'/>"
    "<wire from='sl' to='tc.slip'/>"
    "<wire from='tc.T' to='veh.T'/><wire from='tc.J' to='veh.J'/>"
    "<wire from='veh.w' to='tc.w drag'/><wire from='drag' to='veh.T_load'/>"
    "<wire from='eng.KE' to='KE.u1'/><wire from='tc.KE' to='KE.u2'/><wire from='veh.KE' to='KE.u3'/>"
    "<wire from='tc.E_fluid' to='loss.u1'/><wire from='tc.E_lockup' to='loss.u2'/>"
    "<wire from='tc.E_pump' to='loss.u3'/><wire from='veh.E' to='loss.u4'/>"
    "</diagram>";

static double balance(const ts_sim *s, int W, int KE, int L);

static void tc_effect_inputs(void) {
  static char buf[8192];
  snprintf(buf, sizeof buf, tc_slip_xml, "30*pi/30", tc_csv);
  ts_sim *s = load(buf);
  CHECK(s != NULL);
  if (!s) return;
  int lk = ts_trace(s, "tc.locked", 0), wp = ts_trace(s, "tc.w", 0), wt = ts_trace(s, "veh.w", 0),
      T = ts_trace(s, "tc.T", 0), El = ts_trace(s, "tc.E_lockup", 0), W = ts_trace(s, "eng.E", 0),
      KE = ts_trace(s, "KE", 0), L = ts_trace(s, "loss", 0), sr = ts_trace(s, "tc.SR", 0);
  CHECK(run(s) == 0);
  const double slip = 30 * RPM;
  CHECK(ts_at(s, lk, 2.9) == 1 && ts_at(s, lk, 4.0) == 1);
  CHECK_NEAR(ts_at(s, wp, 2.9), ts_at(s, wt, 2.9), 1e-12); /* before the slip: one speed */
  CHECK_NEAR(ts_at(s, wp, 3.0), ts_at(s, wt, 3.0), 1e-12); /* latched at 3 s, from 3.01 s */
  for (double t = 3.01; t < 4.99; t += 0.37) {
    CHECK_NEAR(ts_at(s, wp, t) - ts_at(s, wt, t), slip, 1e-9);
    CHECK_NEAR(ts_at(s, T, t), 120, 1e-9);                  /* the torque passes as it is */
  }
  CHECK_NEAR(ts_at(s, sr, 4.0), ts_at(s, wt, 4.0) / ts_at(s, wp, 4.0), 1e-12);
  /* E_lockup: the clutch torque x slip, 120 N*m x 30 rpm x 1 s = 376.99 J between 3.5 and
   * 4.5 s, less the part of the torque that accelerates the pump side (engine 0.2 + pump 0.05
   * kg*m^2) rather than crossing the clutch: J_s x slip x (turbine speed gained) */
  CHECK_NEAR(ts_at(s, El, 4.5) - ts_at(s, El, 3.5),
             120 * slip * 1.0 - 0.25 * slip * (ts_at(s, wt, 4.5) - ts_at(s, wt, 3.5)), 1e-6);
  /* the release at 5 s: the pump speed state continues from turbine + slip (the balance
   * below would break otherwise) */
  CHECK(ts_at(s, lk, 5.01) == 0);
  /* energy: engine work = kinetic energy gained + losses, through the jump of the pump speed */
  CHECK(balance(s, W, KE, L) < 1e-6 * ts_last(s, W));
  ts_free(s);

  /* a negative slip command counts as 0: one speed */
  snprintf(buf, sizeof buf, tc_slip_xml, "-5", tc_csv);
  s = load(buf);
  CHECK(s != NULL);
  if (!s) return;
  wp = ts_trace(s, "tc.w", 0);
  wt = ts_trace(s, "veh.w", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_at(s, wp, 4.0), ts_at(s, wt, 4.0), 1e-12);
  ts_free(s);

  /* driven back (negative torque through the clutch, turbine held at 100 rad/s): no slip,
   * the clutch holds fully locked; driving (positive torque): pump = turbine + slip */
  const char *held =
      "<diagram format='1'><solver type='rk4' step='0.01' stop='1'/>"
      "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
      "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
      "<block name='wt' type='constant'><param name='value' value='100'/></block>"
      "<block name='on' type='constant'><param name='value' value='1'/></block>"
      "<block name='sl' type='constant'><param name='value' value='5'/></block>"
      "<block name='tc' type='torque_converter'><param name='file' value='%s'/>"
      "<param name='locked0' value='true'/><param name='lockup_efficiency' value='1'/></block>"
      "<wire from='Te' to='eng.T'/><wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/>"
      "<wire from='tc.w' to='eng.w'/><wire from='wt' to='tc.w'/><wire from='on' to='tc.lock'/>"
      "<wire from='sl' to='tc.slip'/></diagram>";
  const char *torques[] = {"-30", "30"};
  for (int i = 0; i < 2; i++) {
    char x[4096];
    snprintf(x, sizeof x, held, torques[i], tc_csv);
    s = load(x);
    CHECK(s != NULL);
    if (!s) return;
    wp = ts_trace(s, "tc.w", 0);
    El = ts_trace(s, "tc.E_lockup", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(ts_last(s, wp), i ? 105.0 : 100.0, 1e-12);
    /* driving: 30 N*m x 5 rad/s over 1 s (the slip is set at the first update, t = 0), less
     * the kinetic energy the pump side (0.2) took at the jump, 0.2/2 (105^2 - 100^2) = 102.5 J */
    CHECK_NEAR(ts_last(s, El), i ? 30 * 5 * 1.0 - 102.5 : 0.0, 1e-9);
    ts_free(s);
  }

  /* open: the turbine held at 0 with the pump decoupled (open 1): no fluid torque, the pump
   * runs up freely (10 N*m / 0.2 kg*m^2 = 50 rad/s^2); open 0.5 halves the capacity, so the
   * stall speed is sqrt(2) x K(0) sqrt(T) and the turbine torque TR(0) T as without it */
  const char *opn =
      "<diagram format='1'><solver type='rk4' step='0.01' stop='%s'/>"
      "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
      "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
      "<block name='wt' type='constant'><param name='value' value='0'/></block>"
      "<block name='off' type='constant'><param name='value' value='0'/></block>"
      "<block name='op' type='constant'><param name='value' value='%s'/></block>"
      "<block name='tc' type='torque_converter'><param name='file' value='%s'/>"
      "<param name='w0' value='50'/></block>"
      "<wire from='Te' to='eng.T'/><wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/>"
      "<wire from='tc.w' to='eng.w'/><wire from='wt' to='tc.w'/><wire from='off' to='tc.lock'/>"
      "<wire from='op' to='tc.open'/></diagram>";
  char x[4096];
  snprintf(x, sizeof x, opn, "1", "10", "1", tc_csv);
  s = load(x);
  CHECK(s != NULL);
  if (!s) return;
  wp = ts_trace(s, "tc.w", 0);
  T = ts_trace(s, "tc.T", 0);
  CHECK(run(s) == 0);
  CHECK(ts_at(s, T, 0.5) == 0 && ts_last(s, T) == 0);
  CHECK_NEAR(ts_last(s, wp), 50 + 50 * 1.0, 1e-9);
  ts_free(s);
  snprintf(x, sizeof x, opn, "5", "150", "0.5", tc_csv);
  s = load(x);
  CHECK(s != NULL);
  if (!s) return;
  wp = ts_trace(s, "tc.w", 0);
  T = ts_trace(s, "tc.T", 0);
  CHECK(run(s) == 0);
  const double K0 = 144.4 * RPM;
  CHECK_NEAR(ts_last(s, wp), sqrt(2.0) * K0 * sqrt(150), 1e-7 * K0 * sqrt(150));
  CHECK_NEAR(ts_last(s, T), 300, 1e-6);
  ts_free(s);
}

/* ---- gearbox ------------------------------------------------------------------------------- */

/* constant input torque T through an upstream inertia into the gearbox in gear 2, output speed
 * held at 50 rad/s; one second */
static const char *gb_steady =
    "<diagram format='1'><solver type='rk4' step='0.01' stop='1'/>"
    "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
    "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
    "<block name='wo' type='constant'><param name='value' value='50'/></block>"
    "<block name='g' type='constant'><param name='value' value='2'/></block>"
    "<block name='gb' type='gearbox'><param name='ratios' value='[3.5 2 1.3 1]'/>"
    "<param name='gear0' value='2'/><param name='J_in' value='0.04'/>"
    "<param name='J_out' value='0.01'/><param name='J_gear' value='[0.01 0.02 0.03 0.04]'/>%s"
    "</block>"
    "<wire from='Te' to='eng.T'/><wire from='eng.T' to='gb.T'/><wire from='eng.J' to='gb.J'/>"
    "<wire from='gb.w' to='eng.w'/><wire from='wo' to='gb.w'/><wire from='g' to='gb.gear_cmd'/>"
    "</diagram>";

static ts_sim *gb_steady_load(const char *T, const char *extra) {
  static char buf[8192];
  snprintf(buf, sizeof buf, gb_steady, T, extra);
  return load(buf);
}

static void gb_ratios(void) {
  /* driving: T x ratio x efficiency, speed / ratio, J x ratio^2 */
  ts_sim *s = gb_steady_load("100", "<param name='efficiency' value='[0.95 0.97 0.98 0.99]'/>");
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "gb.T", 0), w = ts_trace(s, "gb.w", 0), J = ts_trace(s, "gb.J", 0),
      KE = ts_trace(s, "gb.KE", 0), Em = ts_trace(s, "gb.E_mesh", 0),
      Es = ts_trace(s, "gb.E_spin", 0), g = ts_trace(s, "gb.gear", 0),
      sh = ts_trace(s, "gb.shifting", 0), Tr = ts_trace(s, "gb.T_red", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, T), 100 * 2 * 0.97, 1e-12);
  CHECK_NEAR(ts_last(s, w), 100, 1e-12);
  CHECK_NEAR(ts_last(s, J), (0.2 + 0.04 + 0.02) * 4 + 0.01, 1e-12);
  CHECK_NEAR(ts_last(s, KE), 0.5 * (0.04 + 0.02) * 100 * 100 + 0.5 * 0.01 * 50 * 50, 1e-9);
  CHECK_NEAR(ts_last(s, Em), 100 * 0.03 * 100 * 1.0, 1e-9); /* 300 W for 1 s */
  CHECK(ts_last(s, Es) == 0 && ts_last(s, g) == 2 && ts_last(s, sh) == 0 && ts_last(s, Tr) == 0);
  ts_free(s);
  /* driven back (power from the output): T x ratio / efficiency, the loss still positive */
  s = gb_steady_load("-100", "<param name='efficiency' value='0.97'/>");
  CHECK(s != NULL);
  if (!s) return;
  T = ts_trace(s, "gb.T", 0);
  Em = ts_trace(s, "gb.E_mesh", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, T), -100 * 2 / 0.97, 1e-12);
  CHECK_NEAR(ts_last(s, Em), (-100 + 100 / 0.97) * 100, 1e-9);
  ts_free(s);
}

/* T_drag (the spin_loss effect): extra drag at the input, added to the spin loss in gear and
 * in neutral, booked in E_spin; it may be computed from the gearbox's own input speed. */
static const char *gb_drag =
    "<diagram format='1'><solver type='rk4' step='0.01' stop='1'/>"
    "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
    "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
    "<block name='wo' type='constant'><param name='value' value='50'/></block>"
    "<block name='g' type='constant'><param name='value' value='%s'/></block>"
    "<block name='gb' type='gearbox'><param name='ratios' value='[3.5 2 1.3 1]'/>"
    "<param name='gear0' value='%s'/><param name='J_in' value='0.04'/><param name='w0' value='100'/>"
    "<param name='efficiency' value='0.97'/>%s</block>%s"
    "<wire from='Te' to='eng.T'/><wire from='eng.T' to='gb.T'/><wire from='eng.J' to='gb.J'/>"
    "<wire from='gb.w' to='eng.w'/><wire from='wo' to='gb.w'/><wire from='g' to='gb.gear_cmd'/>"
    "</diagram>";

static void gb_drag_input(void) {
  static char buf[8192];
  const char *cdrag = "<block name='d' type='constant'><param name='value' value='%s'/></block>"
                      "<wire from='d' to='gb.T_drag'/>";
  const char *map = "<param name='loss_speed' value='[0 200]'/><param name='loss_table' value='[1 3]'/>";
  const struct {
    const char *drag, *params;
    double Tspin; /* spin torque at 100 rad/s: map (2 N*m there, or none) + drag */
  } cases[] = {{"2", "", 2}, {"2", map, 4}, {"-5", map, 0}, {"-5", "", 0}};
  for (int i = 0; i < 4; i++) {
    char d[256];
    snprintf(d, sizeof d, cdrag, cases[i].drag);
    snprintf(buf, sizeof buf, gb_drag, "100", "2", "2", cases[i].params, d);
    ts_sim *s = load(buf);
    CHECK(s != NULL);
    if (!s) return;
    int T = ts_trace(s, "gb.T", 0), Es = ts_trace(s, "gb.E_spin", 0),
        Em = ts_trace(s, "gb.E_mesh", 0), w = ts_trace(s, "gb.w", 0);
    CHECK(run(s) == 0);
    const double Tn = 100 - cases[i].Tspin;
    CHECK_NEAR(ts_last(s, w), 100, 1e-12);                    /* the speed is untouched */
    CHECK_NEAR(ts_last(s, T), Tn * 2 * 0.97, 1e-12);
    CHECK_NEAR(ts_last(s, Es), cases[i].Tspin * 100 * 1.0, 1e-9);
    CHECK_NEAR(ts_last(s, Em), Tn * 0.03 * 100 * 1.0, 1e-9);
    ts_free(s);
  }
  /* neutral: the input runs free, (0.2 + 0.04) dw/dt = 10 - 2 from 100 rad/s; E_spin is the
   * drag's work, 2 x (100 + 133.33) / 2 */
  char d[256];
  snprintf(d, sizeof d, cdrag, "2");
  snprintf(buf, sizeof buf, gb_drag, "10", "0", "0", "", d);
  ts_sim *s = load(buf);
  CHECK(s != NULL);
  if (!s) return;
  int w = ts_trace(s, "gb.w", 0), Es = ts_trace(s, "gb.E_spin", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, w), 100 + 8 / 0.24 * 1.0, 1e-9);
  CHECK_NEAR(ts_last(s, Es), 2 * (100 + 100 + 8 / 0.24) / 2 * 1.0, 1e-9);
  ts_free(s);
  /* a drag from the gearbox's own input speed (0.02 N*m per rad/s): no algebraic loop */
  snprintf(buf, sizeof buf, gb_drag, "100", "2", "2", "",
           "<block name='k' type='gain'><param name='k' value='0.02'/></block>"
           "<wire from='gb.w' to='k'/><wire from='k' to='gb.T_drag'/>");
  s = load(buf);
  CHECK(s != NULL);
  if (!s) return;
  Es = ts_trace(s, "gb.E_spin", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, Es), 2.0 * 100 * 1.0, 1e-9);
  ts_free(s);
}

static void gb_loss_map(void) {
  /* gear 2, input 100 rad/s, 150 N*m, on a (gear, speed, torque) map: trilinear halfway in
   * each axis. Gear 1: speed 0 -> [1 2 3], speed 200 -> [3 5 7]; gear 3: [2 4 6], [6 10 14]
   * at torques 0, 100, 200. At 150 N*m: gear 1 2.5 and 6 -> 4.25; gear 3 5 and 12 -> 8.5;
   * loss 6.375 N*m. At 0 N*m: gear 1 2, gear 3 4 -> spin 3 N*m, mesh 3.375 N*m. With the 97 %
   * efficiency on the rest: T_out = (150 - 6.375) x 0.97 x 2; spin 300 W, mesh 337.5 W +
   * 143.625 x 0.03 x 100 W */
  const double Tout = (150 - 6.375) * 0.97 * 2, Ps = 300, Pm = 337.5 + 143.625 * 0.03 * 100;
  ts_sim *s = gb_steady_load("150",
                             "<param name='efficiency' value='0.97'/>"
                             "<param name='loss_gear' value='[1 3]'/>"
                             "<param name='loss_speed' value='[0 200]'/>"
                             "<param name='loss_torque' value='[0 100 200]'/>"
                             "<param name='loss_table' value='[1 2 3 3 5 7 2 4 6 6 10 14]'/>");
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "gb.T", 0), Em = ts_trace(s, "gb.E_mesh", 0), Es = ts_trace(s, "gb.E_spin", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, T), Tout, 1e-12);
  CHECK_NEAR(ts_last(s, Es), Ps, 1e-9);
  CHECK_NEAR(ts_last(s, Em), Pm, 1e-9);
  ts_free(s);

  /* the same map from a CSV in long format, speed in rpm (converted at load) */
  char path[256];
  snprintf(path, sizeof path, "/tmp/test_transmission_%d.csv", (int)getpid());
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fprintf(f, "# gear loss map\ngear,speed_rpm,torque_Nm,loss_Nm\n");
  const double v[12] = {1, 2, 3, 3, 5, 7, 2, 4, 6, 6, 10, 14};
  for (int k = 0; k < 12; k++)
    fprintf(f, "%d,%.17g,%d,%g\n", k < 6 ? 1 : 3, (k / 3) % 2 ? 200 / RPM : 0.0, 100 * (k % 3),
            v[k]);
  fclose(f);
  char extra[512];
  snprintf(extra, sizeof extra, "<param name='efficiency' value='0.97'/>"
           "<param name='loss_file' value='%s'/>"
           "<param name='loss_columns' value='gear speed torque loss'/>", path);
  s = gb_steady_load("150", extra);
  CHECK(s != NULL);
  if (s) {
    T = ts_trace(s, "gb.T", 0);
    Em = ts_trace(s, "gb.E_mesh", 0);
    Es = ts_trace(s, "gb.E_spin", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(ts_last(s, T), Tout, 1e-9);
    CHECK_NEAR(ts_last(s, Es), Ps, 1e-7);
    CHECK_NEAR(ts_last(s, Em), Pm, 1e-7);
    ts_free(s);
  }
  /* a subset of the axes, (speed, torque): [1 2 3; 3 5 7] at torques 0, 100, 200 and speeds
   * 0, 200; at (100, 150) the loss is (2.5 + 6) / 2 = 4.25, the spin part (1 + 3) / 2 = 2 */
  s = gb_steady_load("150", "<param name='loss_speed' value='[0 200]'/>"
                            "<param name='loss_torque' value='[0 100 200]'/>"
                            "<param name='loss_table' value='[1 2 3; 3 5 7]'/>");
  CHECK(s != NULL);
  if (s) {
    T = ts_trace(s, "gb.T", 0);
    Es = ts_trace(s, "gb.E_spin", 0);
    Em = ts_trace(s, "gb.E_mesh", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(ts_last(s, T), (150 - 4.25) * 2, 1e-12);
    CHECK_NEAR(ts_last(s, Es), 2 * 100, 1e-9);
    CHECK_NEAR(ts_last(s, Em), 2.25 * 100, 1e-9);
    ts_free(s);
  }
  /* an efficiency map over torque: 90 % at 0, 98 % at 200 N*m -> 96 % at 150 */
  s = gb_steady_load("150", "<param name='loss_type' value='efficiency'/>"
                            "<param name='loss_torque' value='[0 200]'/>"
                            "<param name='loss_table' value='[0.9 0.98]'/>");
  CHECK(s != NULL);
  if (s) {
    T = ts_trace(s, "gb.T", 0);
    Em = ts_trace(s, "gb.E_mesh", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(ts_last(s, T), 150 * 0.96 * 2, 1e-12);
    CHECK_NEAR(ts_last(s, Em), 150 * 0.04 * 100, 1e-9);
    ts_free(s);
  }
  unlink(path);
}

/* An engine-like inertia (constant torque less reduce x the gearbox's T_red) through the gearbox into a vehicle-like load with quadratic drag; the gear command
 * follows a table over time. Sums give the audit. */
static const char *gb_vehicle =
    "<diagram format='1'><solver type='rk4' step='0.01' stop='%s'/>"
    "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
    "<block name='red' type='gain'><param name='k' value='%s'/></block>"
    "<block name='Tn' type='sum'><param name='signs' value='+-'/></block>"
    "<block name='eng' type='inertia'><param name='J' value='0.2'/></block>"
    "<block name='clock' type='clock'/>"
    "<block name='cmd' type='lookup'><param name='bp1' value='%s'/>"
    "<param name='table' value='%s'/><param name='method' value='previous'/></block>"
    "<block name='gb' type='gearbox'><param name='ratios' value='[3 2 1.4 1]'/>"
    "<param name='J_in' value='0.05'/><param name='J_out' value='0.02'/>"
    "<param name='J_gear' value='[0.01 0.02 0.015 0.01]'/>"
    "<param name='loss_gear' value='[1 4]'/><param name='loss_speed' value='[0 500]'/>"
    "<param name='loss_torque' value='[-200 0 200]'/>"
    "<param name='loss_table' value='[6 2 6 12 4 12; 5 1 5 10 3 10]'/></block>"
    "<block name='sq' type='math'><param name='function' value='square'/></block>"
    "<block name='drag' type='gain'><param name='k' value='0.01'/></block>"
    "<block name='veh' type='rotating_load'><param name='J' value='40'/>"
    "<param name='w0' value='%s'/></block>"
    "<block name='KE' type='sum'><param name='signs' value='+++'/></block>"
    "<block name='loss' type='sum'><param name='signs' value='+++++'/></block>"
    "<wire from='Te' to='Tn.u1'/><wire from='gb.T_red' to='red'/><wire from='red' to='Tn.u2'/>"
    "<wire from='Tn' to='eng.T'/>"
    "<wire from='eng.T' to='gb.T'/><wire from='eng.J' to='gb.J'/><wire from='gb.w' to='eng.w'/>"
    "<wire from='clock' to='cmd'/><wire from='cmd' to='gb.gear_cmd'/>"
    "<wire from='gb.T' to='veh.T'/><wire from='gb.J' to='veh.J'/>"
    "<wire from='veh.w' to='gb.w sq'/><wire from='sq' to='drag'/><wire from='drag' to='veh.T_load'/>"
    "<wire from='eng.KE' to='KE.u1'/><wire from='gb.KE' to='KE.u2'/><wire from='veh.KE' to='KE.u3'/>"
    "<wire from='gb.E_spin' to='loss.u1'/><wire from='gb.E_mesh' to='loss.u2'/>"
    "<wire from='gb.E_inertia' to='loss.u3'/><wire from='gb.E_shift' to='loss.u4'/>"
    "<wire from='veh.E' to='loss.u5'/>"
    "</diagram>";

static ts_sim *gb_vehicle_load(const char *stop, const char *T, const char *reduce,
                               const char *bp, const char *gears, const char *w0) {
  static char buf[8192];
  snprintf(buf, sizeof buf, gb_vehicle, stop, T, reduce, bp, gears, w0);
  return load(buf);
}

/* engine work = kinetic energy gained + every loss, worst residual over the run */
static double balance(const ts_sim *s, int W, int KE, int L) {
  double worst = 0;
  for (long i = 0; i < s->n; i++)
    worst = tl_worst(worst, fabs(s->v[W][i] - (s->v[KE][i] - s->v[KE][0]) - s->v[L][i]));
  return worst;
}

/* E_shift >= 0 throughout, and any decrease (the kinetic energy booked at an engagement) is
 * below 0.1 % of the slip energy */
static int shift_monotone(const ts_sim *s, int Esh) {
  int ok = 1;
  const double tol = 1e-3 * s->v[Esh][s->n - 1];
  for (long i = 1; i < s->n; i++)
    ok &= s->v[Esh][i] >= 0 && s->v[Esh][i] >= s->v[Esh][i - 1] - tol;
  return ok;
}

static void gb_shifts_power_on(void) {
  static const double R[] = {0, 3, 2, 1.4, 1};
  /* 150 N*m: up 1-2 at 2 s, 2-3 at 4 s, down 3-2 at 6 s, 2-1 at 8 s */
  ts_sim *s = gb_vehicle_load("10", "150", "1", "[0 2 4 6 8]", "[1 2 3 2 1]", "60");
  CHECK(s != NULL);
  if (!s) return;
  int win = ts_trace(s, "gb.w", 0), wo = ts_trace(s, "veh.w", 0), g = ts_trace(s, "gb.gear", 0),
      sh = ts_trace(s, "gb.shifting", 0), Tr = ts_trace(s, "gb.T_red", 0),
      T = ts_trace(s, "gb.T", 0), Esh = ts_trace(s, "gb.E_shift", 0),
      Ei = ts_trace(s, "gb.E_inertia", 0), W = ts_trace(s, "eng.E", 0), KE = ts_trace(s, "KE", 0),
      L = ts_trace(s, "loss", 0);
  CHECK(run(s) == 0);
  /* each shift synchronises for exactly the shift time, 0.5 s (50 steps), reporting gear 0,
   * and ends with the input at the new gear's synchronous speed */
  static const double t_shift[] = {2, 4, 6, 8};
  static const int from[] = {1, 2, 3, 2}, to[] = {2, 3, 2, 1};
  for (int k = 0; k < 4; k++) {
    long first = -1, last = -1;
    for (long i = 0; i < s->n; i++)
      if (s->v[sh][i] == 1 && s->t[i] > t_shift[k] - 0.1 && s->t[i] < t_shift[k] + 1) {
        if (first < 0) first = i;
        last = i;
      }
    CHECK(first > 0 && last > first);
    if (first <= 0 || last <= first) continue;
    CHECK_NEAR(s->t[first], t_shift[k] + 0.01, 1e-9);
    CHECK_NEAR(s->t[last], t_shift[k] + 0.5, 1e-9);
    CHECK(s->v[g][first - 1] == from[k] && s->v[g][first] == 0 && s->v[g][last] == 0 &&
          s->v[g][last + 1] == to[k]);
    CHECK(fabs(s->v[win][last] - R[to[k]] * s->v[wo][last]) < 1e-2);
    CHECK_NEAR(s->v[win][last + 1], R[to[k]] * s->v[wo][last + 1], 1e-9);
    /* upshifts slow the input, downshifts speed it up, along the plan */
    const double dw = s->v[win][last] - s->v[win][first - 1];
    CHECK(to[k] > from[k] ? dw < -20 : dw > 20);
    /* the torque reduction request: the input's inertia torque, only in power-on upshifts */
    const double tr_mid = s->v[Tr][(first + last) / 2];
    if (to[k] > from[k]) {
      /* J_s = 0.2 + 0.05 slowed along the plan: the initial slip over 0.5 s, less the new
       * synchronous speed's own acceleration */
      const double e0 = s->v[win][first - 1] * (1 - R[to[k]] / R[from[k]]);
      const double a_out = (s->v[wo][last] - s->v[wo][first]) / (s->t[last] - s->t[first]);
      CHECK(fabs(tr_mid - 0.25 * (e0 / 0.5 - R[to[k]] * a_out)) < 0.02 * tr_mid);
      /* with the engine torque reduced, the output torque shows no inertia surge: it stays
       * below the engine torque through the new ratio */
      for (long i = first; i <= last; i++) CHECK(s->v[T][i] < 150 * R[to[k]]);
    } else {
      CHECK(tr_mid == 0);
    }
  }
  CHECK(ts_at(s, Tr, 3.0) == 0);
  /* E_shift is never negative and never decreases, but for the kinetic energy booked at an
   * engagement, which is tiny (the slip is then about zero, of either sign) */
  CHECK(shift_monotone(s, Esh));
  CHECK(ts_at(s, Esh, 2.6) > 1000); /* a 1-2 upshift at 150 N*m slips about 2.7 kJ */
  CHECK(ts_at(s, Ei, 2.6) > ts_at(s, Ei, 1.9));
  CHECK(balance(s, W, KE, L) < 1e-6 * ts_last(s, W));
  ts_free(s);

  /* without the torque reduction the 1-2 upshift surges: the output torque exceeds the
   * engine torque through the new ratio */
  s = gb_vehicle_load("3", "150", "0", "[0 2]", "[1 2]", "60");
  CHECK(s != NULL);
  if (s) {
    T = ts_trace(s, "gb.T", 0);
    W = ts_trace(s, "eng.E", 0);
    KE = ts_trace(s, "KE", 0);
    L = ts_trace(s, "loss", 0);
    CHECK(run(s) == 0);
    CHECK(ts_at(s, T, 2.25) > 150 * 2 + 10);
    CHECK(balance(s, W, KE, L) < 1e-6 * ts_last(s, W));
    ts_free(s);
  }
}

static void gb_shifts_power_off_neutral(void) {
  /* engine braking (-30 N*m) while coasting: power-off up- and downshifts, neutral, engaging
   * from neutral; the audit closes and E_shift never decreases by more than a rounding */
  ts_sim *s = gb_vehicle_load("9", "-30", "1", "[0 0.5 1.5 2.5 3.5 4.5 5.5 6.5 7.5]",
                              "[1 2 3 2 1 0 2 0 4]", "100");
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "gb.T", 0), J = ts_trace(s, "gb.J", 0), g = ts_trace(s, "gb.gear", 0),
      win = ts_trace(s, "gb.w", 0), Esh = ts_trace(s, "gb.E_shift", 0),
      W = ts_trace(s, "eng.E", 0), KE = ts_trace(s, "KE", 0), L = ts_trace(s, "loss", 0),
      Es = ts_trace(s, "gb.E_spin", 0);
  CHECK(run(s) == 0);
  /* neutral from 4.5 s: no torque out, only J_out; the input runs down under the engine drag
   * and the spin loss */
  CHECK(ts_at(s, T, 5.0) == 0 && ts_at(s, g, 5.0) == 0);
  CHECK_NEAR(ts_at(s, J, 5.0), 0.02, 1e-15);
  CHECK(ts_at(s, win, 5.4) < ts_at(s, win, 4.6) - 50);
  CHECK(ts_at(s, Es, 5.4) > ts_at(s, Es, 4.6));
  CHECK(ts_at(s, g, 6.25) == 2 && ts_at(s, g, 8.5) == 4);
  CHECK(ts_at(s, T, 4.3) < 0); /* coasting in first: torque flows back to the engine */
  CHECK(shift_monotone(s, Esh));
  CHECK(balance(s, W, KE, L) < 1e-6 * fabs(ts_last(s, W)));
  ts_free(s);
}

static void gb_shifts_tire(void) {
  /* the same engine-like inertia through gearbox and final drive into a tire and the vehicle
   * body: the wheel speed answers the torque within a few steps through the tire's slip, so a
   * synchronisation that fed on the output speed's step-to-step derivative would oscillate.
   * Up 1-2-3, then a kickdown 3-1 at 8 m/s (the input nearly triples in 0.5 s) */
  const char *xml =
      "<diagram format='1'><solver type='rk4' step='0.01' stop='7'/>"
      "<block name='Te' type='constant'><param name='value' value='150'/></block>"
      "<block name='Tn' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='eng' type='inertia'><param name='J' value='0.25'/></block>"
      "<block name='clock' type='clock'/>"
      "<block name='cmd' type='lookup'><param name='bp1' value='[0 1 3 5]'/>"
      "<param name='table' value='[1 2 3 1]'/><param name='method' value='previous'/></block>"
      "<block name='gb' type='gearbox'><param name='ratios' value='[4.14 2.307 1.483 1.024]'/>"
      "<param name='J_in' value='0.03'/><param name='J_gear' value='0.01'/></block>"
      "<block name='fd' type='final_drive'><param name='ratio' value='3.2'/></block>"
      "<block name='tire' type='tire'><param name='radius' value='0.33'/>"
      "<param name='mass' value='1650'/></block>"
      "<block name='body' type='vehicle_body'><param name='m_dyn' value='1650'/>"
      "<param name='v0' value='4'/><param name='A' value='130'/><param name='C' value='0.4'/>"
      "</block>"
      "<block name='KE' type='sum'><param name='signs' value='+++++'/></block>"
      "<block name='loss' type='sum'><param name='signs' value='+++++++'/></block>"
      "<wire from='Te' to='Tn.u1'/><wire from='gb.T_red' to='Tn.u2'/><wire from='Tn' to='eng.T'/>"
      "<wire from='eng.T' to='gb.T'/><wire from='eng.J' to='gb.J'/><wire from='gb.w' to='eng.w'/>"
      "<wire from='clock' to='cmd'/><wire from='cmd' to='gb.gear_cmd'/>"
      "<wire from='gb.T' to='fd.T'/><wire from='gb.J' to='fd.J'/><wire from='fd.w' to='gb.w'/>"
      "<wire from='fd.T' to='tire.T'/><wire from='fd.J' to='tire.J'/><wire from='tire.w' to='fd.w'/>"
      "<wire from='tire.F' to='body.F'/><wire from='tire.m_eq' to='body.m_eq'/>"
      "<wire from='body.v' to='tire.v'/>"
      "<wire from='eng.KE' to='KE.u1'/><wire from='gb.KE' to='KE.u2'/><wire from='fd.KE' to='KE.u3'/>"
      "<wire from='tire.KE' to='KE.u4'/><wire from='body.KE' to='KE.u5'/>"
      "<wire from='gb.E_spin' to='loss.u1'/><wire from='gb.E_mesh' to='loss.u2'/>"
      "<wire from='gb.E_inertia' to='loss.u3'/><wire from='gb.E_shift' to='loss.u4'/>"
      "<wire from='tire.E_slip' to='loss.u5'/><wire from='tire.E_rr' to='loss.u6'/>"
      "<wire from='body.E_road' to='loss.u7'/>"
      "</diagram>";
  ts_sim *s = load(xml);
  CHECK(s != NULL);
  if (!s) return;
  int win = ts_trace(s, "gb.w", 0), sh = ts_trace(s, "gb.shifting", 0), v = ts_trace(s, "body.v", 0),
      Esh = ts_trace(s, "gb.E_shift", 0), W = ts_trace(s, "eng.E", 0), KE = ts_trace(s, "KE", 0),
      L = ts_trace(s, "loss", 0), g = ts_trace(s, "gb.gear", 0);
  CHECK(run(s) == 0);
  /* smooth synchronisations: the input's acceleration changes little from step to step */
  double jump = 0;
  for (long i = 2; i < s->n; i++)
    if (s->v[sh][i] == 1 && s->v[sh][i - 2] == 1)
      jump = tl_worst(jump, fabs(s->v[win][i] - 2 * s->v[win][i - 1] + s->v[win][i - 2]));
  CHECK(jump < 0.5); /* rad/s per step^2; an oscillation would be tens */
  CHECK(ts_at(s, g, 2.0) == 2 && ts_at(s, g, 4.0) == 3 && ts_at(s, g, 6.0) == 1);
  /* the kickdown pulls the input up with the vehicle's help (a power-off-like synchronisation:
   * 150 N*m cannot do it alone), but the vehicle only slows modestly */
  CHECK(ts_at(s, v, 5.5) > 0.8 * ts_at(s, v, 5.0));
  CHECK(shift_monotone(s, Esh));
  CHECK(balance(s, W, KE, L) < 1e-6 * ts_last(s, W));
  ts_free(s);
}

/* ---- final drive --------------------------------------------------------------------------- */

static double fd_value(const char *T, const char *params, const char *signal) {
  char buf[4096];
  snprintf(buf, sizeof buf,
           "<diagram format='1'><solver type='rk4' step='0.01' stop='1'/>"
           "<block name='Te' type='constant'><param name='value' value='%s'/></block>"
           "<block name='w' type='constant'><param name='value' value='30'/></block>"
           "<block name='fd' type='final_drive'><param name='ratio' value='3.5'/>%s</block>"
           "<wire from='Te' to='fd.T'/><wire from='w' to='fd.w'/></diagram>",
           T, params);
  ts_sim *s = load(buf);
  if (!s) return NAN;
  int i = ts_trace(s, signal, 0);
  double v = run(s) == 0 ? ts_last(s, i) : NAN;
  ts_free(s);
  return v;
}

static void final_drive(void) {
  /* paper: a separate RWD differential 96.2 %; a FWD transaxle has its 98 % inside the
   * transmission, so none here; the mixed cases add or remove that 2 % */
  CHECK_NEAR(fd_value("100", "<param name='layout' value='rwd'/>", "fd.T"), 100 * 3.5 * 0.962,
             1e-12);
  CHECK_NEAR(fd_value("-100", "<param name='layout' value='rwd'/>", "fd.T"), -100 * 3.5 / 0.962,
             1e-12);
  CHECK_NEAR(fd_value("100", "", "fd.T"), 350, 1e-12);
  CHECK_NEAR(fd_value("100", "<param name='layout' value='fwd_rwd_trans'/>", "fd.T"), 343,
             1e-12);
  CHECK_NEAR(fd_value("100", "<param name='layout' value='rwd_fwd_trans'/>", "fd.T"),
             350 * 0.962 / 0.98, 1e-12);
  CHECK_NEAR(fd_value("100", "<param name='efficiency' value='0.9'/>", "fd.T"), 315, 1e-12);
  CHECK_NEAR(fd_value("100", "", "fd.w"), 105, 1e-12);
  /* the loss in both directions: 100 N*m at 105 rad/s for 1 s */
  CHECK_NEAR(fd_value("100", "<param name='layout' value='rwd'/>", "fd.E_loss"),
             100 * 0.038 * 105, 1e-9);
  CHECK_NEAR(fd_value("-100", "<param name='layout' value='rwd'/>", "fd.E_loss"),
             (-100 + 100 / 0.962) * 105, 1e-9);
  /* a torque-loss map over speed: 1 N*m at 0, 3 N*m at 210 rad/s -> 2 N*m at 105 */
  CHECK_NEAR(fd_value("100", "<param name='loss_speed' value='[0 210]'/>"
                             "<param name='loss_table' value='[1 3]'/>", "fd.T"),
             98 * 3.5, 1e-12);
  CHECK_NEAR(fd_value("100", "<param name='loss_speed' value='[0 210]'/>"
                             "<param name='loss_table' value='[1 3]'/>", "fd.E_loss"),
             2 * 105, 1e-9);
}

/* ---- a whole driveline --------------------------------------------------------------------- */

static void driveline_audit(void) {
  /* engine -> converter -> gearbox -> final drive -> vehicle: launch through the converter,
   * upshifts with torque reduction, lockup from 2nd gear, a downshift; the audit closes */
  const char *xml =
      "<diagram format='1'><solver type='rk4' step='0.01' stop='12'/>"
      "<block name='Te' type='constant'><param name='value' value='140'/></block>"
      "<block name='Tn' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='eng' type='inertia'><param name='J' value='0.18'/></block>"
      "<block name='clock' type='clock'/>"
      "<block name='cmd' type='lookup'><param name='bp1' value='[0 3 6 9]'/>"
      "<param name='table' value='[1 2 3 2]'/><param name='method' value='previous'/></block>"
      "<block name='lock' type='lookup'><param name='bp1' value='[0 4 10]'/>"
      "<param name='table' value='[0 1 0]'/><param name='method' value='previous'/></block>"
      "<block name='tc' type='torque_converter'><param name='file' value='%s'/>"
      "<param name='k_stall' value='3250/sqrt(1.15*180)'/><param name='tr_stall' value='2.2'/>"
      "<param name='J_pump' value='0.05'/><param name='J_turbine' value='0.03'/>"
      "<param name='w0' value='75'/>"
      "<param name='pump_loss_speed' value='[0 600]'/><param name='pump_loss' value='[2 8]'/>"
      "</block>"
      "<block name='gb' type='gearbox'><param name='ratios' value='[4.14 2.307 1.483 1.024 0.738]'/>"
      "<param name='J_in' value='0.03'/><param name='J_out' value='0.02'/>"
      "<param name='J_gear' value='[0.01 0.012 0.014 0.016 0.018]'/>"
      "<param name='loss_gear' value='[1 5]'/><param name='loss_speed' value='[0 600]'/>"
      "<param name='loss_torque' value='[-200 0 200]'/>"
      "<param name='loss_table' value='[5 1.5 5 9 3 9; 4 1 4 8 2.5 8]'/></block>"
      "<block name='fd' type='final_drive'><param name='ratio' value='3.2'/>"
      "<param name='layout' value='rwd'/><param name='J' value='0.1'/></block>"
      "<block name='sq' type='math'><param name='function' value='square'/></block>"
      "<block name='drag' type='gain'><param name='k' value='0.02'/></block>"
      "<block name='veh' type='rotating_load'><param name='J' value='150'/></block>"
      "<block name='KE' type='sum'><param name='signs' value='+++++'/></block>"
      "<block name='loss' type='sum'><param name='signs' value='+++++++++'/></block>"
      "<wire from='Te' to='Tn.u1'/><wire from='gb.T_red' to='Tn.u2'/><wire from='Tn' to='eng.T'/>"
      "<wire from='eng.T' to='tc.T'/><wire from='eng.J' to='tc.J'/><wire from='tc.w' to='eng.w'/>"
      "<wire from='clock' to='cmd lock'/><wire from='cmd' to='gb.gear_cmd'/>"
      "<wire from='lock' to='tc.lock'/>"
      "<wire from='tc.T' to='gb.T'/><wire from='tc.J' to='gb.J'/><wire from='gb.w' to='tc.w'/>"
      "<wire from='gb.T' to='fd.T'/><wire from='gb.J' to='fd.J'/><wire from='fd.w' to='gb.w'/>"
      "<wire from='fd.T' to='veh.T'/><wire from='fd.J' to='veh.J'/>"
      "<wire from='veh.w' to='fd.w sq'/><wire from='sq' to='drag'/><wire from='drag' to='veh.T_load'/>"
      "<wire from='eng.KE' to='KE.u1'/><wire from='tc.KE' to='KE.u2'/><wire from='gb.KE' to='KE.u3'/>"
      "<wire from='fd.KE' to='KE.u4'/><wire from='veh.KE' to='KE.u5'/>"
      "<wire from='tc.E_fluid' to='loss.u1'/><wire from='tc.E_lockup' to='loss.u2'/>"
      "<wire from='tc.E_pump' to='loss.u3'/><wire from='gb.E_spin' to='loss.u4'/>"
      "<wire from='gb.E_mesh' to='loss.u5'/><wire from='gb.E_inertia' to='loss.u6'/>"
      "<wire from='gb.E_shift' to='loss.u7'/><wire from='fd.E_loss' to='loss.u8'/>"
      "<wire from='veh.E' to='loss.u9'/>"
      "</diagram>";
  ts_sim *s = load(fmt(xml, tc_csv));
  CHECK(s != NULL);
  if (!s) return;
  int W = ts_trace(s, "eng.E", 0), KE = ts_trace(s, "KE", 0), L = ts_trace(s, "loss", 0),
      lk = ts_trace(s, "tc.locked", 0), g = ts_trace(s, "gb.gear", 0),
      wv = ts_trace(s, "veh.w", 0), Ef = ts_trace(s, "tc.E_fluid", 0);
  CHECK(run(s) == 0);
  CHECK(ts_at(s, lk, 5.0) == 1 && ts_at(s, lk, 11.0) == 0);
  CHECK(ts_at(s, g, 7.0) == 3 && ts_at(s, g, 11.0) == 2);
  CHECK(ts_last(s, wv) > 10);
  CHECK(ts_at(s, Ef, 3.0) > 0);
  CHECK(balance(s, W, KE, L) < 1e-6 * ts_last(s, W));
  ts_free(s);
}

/* ---- errors -------------------------------------------------------------------------------- */

#define BLK(type, params) \
  "<diagram format='1'><solver step='0.01' stop='0'/><block name='x' type='" type "'>" params \
  "</block></diagram>"

static void errors(void) {
  /* gearbox */
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 0 1]'/>")),
            "parameter 'ratios': ratio of gear 2 is 0; ratios must be > 0");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 -2 1]'/>")),
            "ratio of gear 2 is -2");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[]'/>")),
            "no gears: give at least one ratio");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='efficiency' value='[0.9 0.95]'/>")),
            "parameter 'efficiency': 2 values for 3 gears; give one, or one per gear");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='efficiency' value='1.2'/>")),
            "efficiency 1 is 1.2; it must be in (0, 1]");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_speed' value='[0 100 200]'/>"
                                      "<param name='loss_torque' value='[0 100 200]'/>"
                                      "<param name='loss_table' value='[1 2 3 4 5 6 7 8]'/>")),
            "parameter 'loss_table': 8 values, but the breakpoints (speed x torque: 3 x 3) "
            "need 9");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_speed' value='[0 100 200]'/>"
                                      "<param name='loss_torque' value='[0 100]'/>"
                                      "<param name='loss_table' value='[1 2 3; 4 5 6]'/>")),
            "parameter 'loss_table': a matrix of 2 rows, but loss_speed has 3 breakpoints");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_speed' value='[0 100 100]'/>"
                                      "<param name='loss_table' value='[1 2 3]'/>")),
            "parameter 'loss_speed': breakpoints must be strictly increasing: element 3 (100) is not "
            "greater than element 2 (100)");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_speed' value='[0 100]'/>")),
            "breakpoints but no values: give loss_table");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_table' value='[1 2]'/>")),
            "values but no breakpoints");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_file' value='%s'/>"
                                      "<param name='loss_columns' value='speed loss'/>")),
            "parameter 'loss_columns': 2 names; give 4: the columns of gear, speed, torque, then "
            "the output");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_columns' value='- speed torque loss'/>")),
            "columns of a CSV file, but loss_file is not given");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='gear0' value='4'/>")),
            "gear 4; the gearbox has gears 0 (neutral) to 3");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='shift_time' value='0'/>")),
            "parameter 'shift_time': must be > 0");
  CHECK_HAS(load_error(BLK("gearbox", "<param name='ratios' value='[3 2 1]'/>"
                                      "<param name='loss_type' value='efficiency'/>"
                                      "<param name='loss_speed' value='[0 100]'/>"
                                      "<param name='loss_table' value='[0.9 1.1]'/>")),
            "efficiency map value 2 is 1.1");
  /* torque converter */
  CHECK_HAS(load_error(BLK("torque_converter", "")),
            "no converter curves: give sr, tr and k, or file");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='sr' value='[0 0.5 0.4]'/>"
                                               "<param name='tr' value='[2 1.5 1]'/>"
                                               "<param name='k' value='[150 160 200]'/>")),
            "parameter 'sr': speed ratio 3 (0.4) is not greater than speed ratio 2 (0.5)");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='sr' value='[0 0.5 1.2]'/>"
                                               "<param name='tr' value='[2 1.5 1]'/>"
                                               "<param name='k' value='[150 160 200]'/>")),
            "speed ratio 3 is 1.2; the curves cover 0..1");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='sr' value='[0 0.5 1]'/>"
                                               "<param name='tr' value='[2 1.5]'/>"
                                               "<param name='k' value='[150 160 200]'/>")),
            "sr, tr and k need the same length (3, 2, 3)");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='sr' value='[0 0.5 1]'/>"
                                               "<param name='tr' value='[2 1.5 1]'/>"
                                               "<param name='k' value='[150 0 200]'/>")),
            "parameter 'k': K factor 2 is 0; it must be > 0");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='file' value='%s'/>"
                                               "<param name='sr' value='[0 1]'/>")),
            "give either sr, tr and k or file, not both");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='file' value='%s'/>"
                                               "<param name='columns' value='speed_ratio torque_ratio'/>")),
            "2 names; give 3");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='file' value='%s'/>"
                                               "<param name='columns' value='speed_ratio torque_ratio nope'/>")),
            "nope");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='file' value='%s'/>"
                                               "<param name='lockup_efficiency' value='0'/>")),
            "parameter 'lockup_efficiency': must be in (0, 1]");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='file' value='%s'/>"
                                               "<param name='tr_stall' value='0.8'/>")),
            "parameter 'tr_stall': must be > 1, or 0 for the curve as given");
  CHECK_HAS(load_error(BLK("torque_converter", "<param name='file' value='%s'/>"
                                               "<param name='pump_loss_speed' value='[0 100]'/>"
                                               "<param name='pump_loss_pressure' value='[0 1e6]'/>"
                                               "<param name='pump_loss' value='[1 2 3]'/>")),
            "3 values, but the breakpoints (speed x pressure: 2 x 2) need 4");
  /* final drive */
  CHECK_HAS(load_error(BLK("final_drive", "<param name='ratio' value='-3'/>")),
            "parameter 'ratio': ratio -3; it must be > 0");
  CHECK_HAS(load_error(BLK("final_drive", "<param name='ratio' value='3'/>"
                                          "<param name='efficiency' value='1.5'/>")),
            "must be in (0, 1], or 0 for the layout's value");
  CHECK_HAS(load_error(BLK("final_drive", "<param name='ratio' value='3'/>"
                                          "<param name='loss_speed' value='[0 10]'/>"
                                          "<param name='loss_torque' value='[0 10]'/>"
                                          "<param name='loss_table' value='[1 2 3]'/>")),
            "3 values, but the breakpoints (speed x torque: 2 x 2) need 4");
  /* run time: a gear command the gearbox does not have */
  ts_sim *s = load("<diagram format='1'><solver step='0.01' stop='1'/>"
                   "<block name='T' type='constant'><param name='value' value='0'/></block>"
                   "<block name='w' type='constant'><param name='value' value='10'/></block>"
                   "<block name='c' type='constant'><param name='value' value='5'/></block>"
                   "<block name='gb' type='gearbox'><param name='ratios' value='[3 2 1]'/>"
                   "<param name='J_in' value='0.1'/></block>"
                   "<wire from='T' to='gb.T'/><wire from='w' to='gb.w'/>"
                   "<wire from='c' to='gb.gear_cmd'/></diagram>");
  CHECK(s != NULL);
  if (s) {
    CHECK(ts_run(s) != 0);
    CHECK_HAS(s->err.msg, "gear_cmd 5 is outside 0 (neutral) to 3");
    ts_free(s);
  }
}

int main(void) {
  const char *top = getenv("top_srcdir");
  snprintf(tc_csv, sizeof tc_csv, "%s/data/transmissions/advisor_tx_auto4_torque_converter.csv",
           top && *top ? top : ".");
  if (tc_csv[0] != '/') { /* the XML goes to /tmp: the curve needs an absolute path */
    char cwd[256], rel[sizeof tc_csv];
    snprintf(rel, sizeof rel, "%s", tc_csv);
    if (getcwd(cwd, sizeof cwd)) snprintf(tc_csv, sizeof tc_csv, "%.255s/%.200s", cwd, rel);
  }
  tc_stall();
  tc_vectors_and_pump_loss();
  tc_coupling_and_overrun();
  tc_lockup();
  tc_effect_inputs();
  gb_ratios();
  gb_loss_map();
  gb_drag_input();
  gb_shifts_power_on();
  gb_shifts_power_off_neutral();
  gb_shifts_tire();
  final_drive();
  driveline_audit();
  errors();
  return tl_done("test_transmission");
}
