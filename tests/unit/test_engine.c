/* test_engine.c: the engine block on a synthetic map whose fuel is a known bilinear function:
 * steady state and clamps, torque lags, idle governor, DFCO and refuel, torque reduction, CDA,
 * transient multiplier, start/stop, energy, and the errors for bad maps and parameters. */
#include <stdarg.h>
#include <sys/stat.h>

#include "testlib.h"
#include "testsim.h"

static char tmpdir[64];

/* ---- the synthetic engine ----------------------------------------------------------------- */

static double rpm(double n) { return n * M_PI / 30; }
/* fuel [kg/s] at n rpm and T N*m: bilinear, so the map's interpolation reproduces it exactly;
 * positive on the grid with a brake efficiency of at most about 30 % (the map reader refuses a
 * negative or too small fuel cell) */
static double F(double n, double T) { return (0.2 + 6e-4 * n + 0.002 * T + 7e-6 * n * T) / 1000; }
static double wot(double n) { return 150 + 0.015 * n; }
static double ct(double n) { return -20 - 0.004 * n; }
static double Fw(double w, double T) { return F(w * 30 / M_PI, T); }
static const double LHV = 42.67e6;

static void write_file(const char *name, const char *text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  FILE *f = fopen(path, "w");
  if (!f) {
    perror(path);
    exit(99);
  }
  fputs(text, f);
  fclose(f);
}

/* A map on speeds n0..n1 rpm (step 500) x torques -60..260 (step 20): fuel scale * F, wot
 * wot_flat (when > 0) or wot(n), ct(n). */
static void write_map(const char *name, double n0, double n1, double scale, double wot_flat) {
  static char buf[1 << 16];
  size_t l = (size_t)snprintf(buf, sizeof buf,
                              "# alphasim engine map: synthetic, bilinear fuel (test)\n"
                              "# displacement_L=2.5 cylinders=4 fuel=tier2_cert "
                              "lhv_MJ_per_kg=42.67\n"
                              "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n");
  for (double n = n0; n <= n1 + 1e-9; n += 500)
    for (double T = -60; T <= 260 + 1e-9; T += 20)
      l += (size_t)snprintf(buf + l, sizeof buf - l, "%g,%g,%.17g,%.17g,%.17g\n", n, T,
                            scale * F(n, T) * 1000, wot_flat > 0 ? wot_flat : wot(n), ct(n));
  write_file(name, buf);
}

/* ---- diagrams ----------------------------------------------------------------------------- */

static char xml[1 << 15];

/* The engine named eng with parameters params (map map.csv and J 0.2 unless given); then
 * body (printf format). */
static const char *diagram(double stop, const char *params, const char *body, ...) {
  char b[1 << 14];
  va_list ap;
  va_start(ap, body);
  vsnprintf(b, sizeof b, body, ap);
  va_end(ap);
  snprintf(xml, sizeof xml,
           "<diagram format='1'><solver stop='%g'/><block name='eng' type='engine'>%s%s%s</block>"
           "%s</diagram>",
           stop, strstr(params, "'map'") ? "" : "<param name='map' value='map.csv'/>",
           strstr(params, "'J'") ? "" : "<param name='J' value='0.2'/>", params, b);
  return xml;
}

#define CONST(name, v) \
  "<block name='" name "' type='constant'><param name='value' value='" v "'/></block>"
#define STEP(name, t, a, b)                                                                  \
  "<block name='" name "' type='step'><param name='time' value='" t "'/><param name='before' " \
  "value='" a "'/><param name='after' value='" b "'/></block>"
#define WIRE(f, t) "<wire from='" f "' to='" t "'/>"

static ts_sim *load(const char *x) {
  ts_sim *s = ts_load_in(tmpdir, x, NULL);
  if (!s) fprintf(stderr, "load failed: %s\n", ts_last_error);
  return s;
}

static int run(ts_sim *s) {
  int rc = ts_run(s);
  if (rc) fprintf(stderr, "run failed: %s\n", s->err.msg);
  return rc;
}

/* Index of the recorded step at time t (the grid is 0.01 s). */
static long at(const ts_sim *s, double t) {
  long k = lround(t / 0.01);
  return k < 0 ? 0 : k >= s->n ? s->n - 1 : k;
}

/* ---- tests -------------------------------------------------------------------------------- */

/* Fixed speed and pedal: the map, the pedal mapping and the WOT/CT clamps. */
static void steady_state(void) {
  const double ns[] = {1200, 2000, 3300, 5900};
  const double ps[] = {0.05, 0.4, 1.0, 1.7};
  for (int i = 0; i < 4; i++) {
    char wv[32], pv[32];
    snprintf(wv, sizeof wv, "%.17g", rpm(ns[i]));
    snprintf(pv, sizeof pv, "%.17g", ps[i]);
    ts_sim *s = load(diagram(1.0, "",
                             CONST("w", "%s") CONST("p", "%s")
                             WIRE("w", "eng.w") WIRE("p", "eng.pedal"),
                             wv, pv));
    CHECK(s != NULL);
    if (!s) return;
    int T = ts_trace(s, "eng.T", 0), Tb = ts_trace(s, "eng.T_brake", 0),
        f = ts_trace(s, "eng.fuel", 0), Tm = ts_trace(s, "eng.T_max", 0),
        r = ts_trace(s, "eng.running", 0), d = ts_trace(s, "eng.dfco", 0),
        J = ts_trace(s, "eng.J", 0);
    CHECK(run(s) == 0);
    /* well above idle: the governor adds nothing (it starts -CT/kp, ~230 rpm, above idle) */
    const double n = ns[i], p = fmin(ps[i], 1), Td = ct(n) + p * (wot(n) - ct(n));
    CHECK_NEAR(ts_last(s, Tb), Td, 1e-9);
    CHECK_NEAR(ts_last(s, T), Td, 1e-9); /* T_acc unconnected */
    CHECK_NEAR(ts_last(s, f), F(n, Td), 1e-15);
    CHECK_NEAR(ts_at(s, f, 0.5), F(n, Td), 1e-15);
    CHECK_NEAR(ts_last(s, Tm), wot(n), 1e-9);
    CHECK(ts_last(s, r) == 1 && ts_last(s, d) == 0);
    CHECK(ts_last(s, J) == 0.2);
    ts_free(s);
  }
  /* beyond the map's speeds the curves hold their end values; pedal below 0 reads 0 */
  ts_sim *s = load(diagram(0.5, "<param name='dfco' value='false'/>",
                           CONST("w", "7000*pi/30") CONST("p", "-0.5") WIRE("w", "eng.w")
                               WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int Tb = ts_trace(s, "eng.T_brake", 0), Tm = ts_trace(s, "eng.T_max", 0),
      f = ts_trace(s, "eng.fuel", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, Tb), ct(6000), 1e-9);
  CHECK_NEAR(ts_last(s, Tm), wot(6000), 1e-9);
  CHECK_NEAR(ts_last(s, f), F(6000, ct(6000)), 1e-15);
  ts_free(s);
}

static const char *load_error(const char *params);

/* Proportional resizing: scale k multiplies WOT, CT, the demand and the fuel, F_k(w, kT) =
 * k F(w, T) (the same BSFC at the same BMEP). */
static void resized(void) {
  const double k = 1.6, n = 2000, p = 0.4;
  ts_sim *s = load(diagram(1.0, "<param name='scale' value='1.6'/>",
                           CONST("w", "2000*pi/30") CONST("p", "0.4")
                           WIRE("w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int Tb = ts_trace(s, "eng.T_brake", 0), f = ts_trace(s, "eng.fuel", 0),
      Tm = ts_trace(s, "eng.T_max", 0), Tn = ts_trace(s, "eng.T_min", 0);
  CHECK(run(s) == 0);
  const double Td = ct(n) + p * (wot(n) - ct(n)); /* the unscaled engine's torque */
  CHECK_NEAR(ts_last(s, Tb), k * Td, 1e-9);
  CHECK_NEAR(ts_last(s, Tm), k * wot(n), 1e-9);
  CHECK_NEAR(ts_last(s, f), k * F(n, Td), 1e-15);
  CHECK(ts_last(s, Tn) < 0 && fabs(ts_last(s, Tn) - k * ct(n)) < 1e-9);
  ts_free(s);
  CHECK(strstr(load_error("<param name='scale' value='0'/>"), "must be > 0") != NULL);
}

/* Naturally aspirated: one lag, tau_air rising, tau_air_down falling (63 % at tau). */
static void lag_na(void) {
  ts_sim *s = load(diagram(3.0, "<param name='tau_air_down' value='0.1'/>",
                           CONST("w", "2000*pi/30") STEP("p1", "0.5", "0.2", "0.8")
                               STEP("p2", "1.5", "0", "-0.6")
                           "<block name='p' type='sum'/>" WIRE("p1", "p.u1") WIRE("p2", "p.u2")
                               WIRE("w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int Tb = ts_trace(s, "eng.T_brake", 0);
  CHECK(run(s) == 0);
  const double c0 = ct(2000), r = wot(2000) - c0, lo = c0 + 0.2 * r, hi = c0 + 0.8 * r;
  CHECK_NEAR(s->v[Tb][at(s, 0.5)], lo, 1e-9);
  CHECK_NEAR((s->v[Tb][at(s, 0.7)] - lo) / (hi - lo), 1 - exp(-1), 1e-6);
  double worst = 0;
  for (long k = at(s, 0.5); k <= at(s, 1.5); k++) {
    double ref = lo + (hi - lo) * (1 - exp(-(s->t[k] - 0.5) / 0.2));
    worst = tl_worst(worst, fabs(s->v[Tb][k] - ref));
  }
  CHECK(worst < 1e-5);
  /* falling from the value reached at 1.5 s with tau_air_down = 0.1 s */
  const double top = s->v[Tb][at(s, 1.5)];
  CHECK_NEAR((top - s->v[Tb][at(s, 1.6)]) / (top - lo), 1 - exp(-1), 1e-5);
  ts_free(s);
}

/* Boosted (flat NA torque 100 N*m): above it, tau_boost then tau_air in series; boost falls at
 * once, the air path with tau_air_down. */
static void lag_boost(void) {
  const double n = 2000, na = 100, wt = wot(n), c0 = ct(n);
  const double p0 = 0.2, T0 = c0 + p0 * (wt - c0);
  ts_sim *s = load(diagram(8.0, "<param name='na_torque' value='100'/>",
                           CONST("w", "2000*pi/30") STEP("p1", "1", "0.2", "1")
                               STEP("p2", "5", "0", "-0.8")
                           "<block name='p' type='sum'/>" WIRE("p1", "p.u1") WIRE("p2", "p.u2")
                               WIRE("w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int Tb = ts_trace(s, "eng.T_brake", 0);
  CHECK(run(s) == 0);
  const double t1 = 0.7, t2 = 0.2;
  double worst = 0;
  for (long k = at(s, 1.0); k <= at(s, 5.0); k++) {
    double t = s->t[k] - 1;
    double series = 1 - (t1 * exp(-t / t1) - t2 * exp(-t / t2)) / (t1 - t2);
    double ref = na - (na - T0) * exp(-t / t2) + (wt - na) * series;
    worst = tl_worst(worst, fabs(s->v[Tb][k] - ref));
  }
  CHECK(worst < 1e-4);
  /* the NA part is at 63 % after tau_air, the boost part far behind (series response) */
  CHECK(s->v[Tb][at(s, 1.2)] < na);
  /* down to the start: the boost part drops at once, then the air path (0.2 s) */
  const double top = s->v[Tb][at(s, 5.0)];
  worst = 0;
  for (long k = at(s, 5.0); k <= at(s, 8.0); k++) {
    double ref = T0 + (top - T0) * exp(-(s->t[k] - 5) / 0.2);
    worst = tl_worst(worst, fabs(s->v[Tb][k] - ref));
  }
  CHECK(worst < 1e-4);
  ts_free(s);
}

/* Idle governor with the engine on a rotating load: holds idle, recovers from a load step. */
static void idle(void) {
  ts_sim *s = load(diagram(15.0, "",
                           CONST("p", "0") STEP("L", "3", "0", "20")
                           "<block name='load' type='rotating_load'><param name='J' value='0.1'/>"
                           "<param name='w0' value='650*pi/30'/></block>"
                           WIRE("eng.T", "load.T") WIRE("eng.J", "load.J") WIRE("L", "load.T_load")
                           WIRE("load.w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int w = ts_trace(s, "load.w", 0), Tb = ts_trace(s, "eng.T_brake", 0),
      r = ts_trace(s, "eng.running", 0), d = ts_trace(s, "eng.dfco", 0),
      f = ts_trace(s, "eng.fuel", 0);
  CHECK(run(s) == 0);
  const double idle_w = rpm(650);
  CHECK_NEAR(s->v[w][at(s, 3.0)], idle_w, 1e-6);
  CHECK_NEAR(s->v[Tb][at(s, 3.0)], 0, 1e-6); /* no load: zero brake torque */
  double wmin = 1e9, rmin = 1, dmax = 0;
  for (long k = 0; k < s->n; k++) {
    wmin = tl_min(wmin, s->v[w][k]);
    rmin = tl_min(rmin, s->v[r][k]);
    dmax = tl_max(dmax, s->v[d][k]);
  }
  CHECK(wmin > rpm(450)); /* dips, does not stall */
  CHECK(wmin < rpm(640));
  CHECK(rmin == 1 && dmax == 0);
  CHECK_NEAR(ts_last(s, w), idle_w, rpm(0.5));
  CHECK_NEAR(ts_last(s, Tb), 20, 0.05);
  CHECK_NEAR(ts_last(s, f), Fw(ts_last(s, w), ts_last(s, Tb)), 1e-9);
  ts_free(s);
}

/* DFCO: cut after the delay, refuel multiplier after a long cut, none after a short one. */
static void dfco(void) {
  const double n = 2000, w = rpm(n);
  for (int longcut = 0; longcut < 2; longcut++) {
    const char *tp = longcut ? "8" : "4";
    char stepb[256];
    snprintf(stepb, sizeof stepb, STEP("p", "%s", "0", "0.3"), tp);
    ts_sim *s = load(diagram(14.0, "<param name='transient_k' value='0'/>",
                             "%s" CONST("w", "2000*pi/30") WIRE("w", "eng.w")
                                 WIRE("p", "eng.pedal"),
                             stepb));
    CHECK(s != NULL);
    if (!s) return;
    int f = ts_trace(s, "eng.fuel", 0), d = ts_trace(s, "eng.dfco", 0),
        Tb = ts_trace(s, "eng.T_brake", 0), m = ts_trace(s, "eng.m_fuel", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(s->v[f][at(s, 1.99)], F(n, ct(n)), 1e-15);
    /* decided by the update at 2.0 s, so logged from the next step */
    CHECK(s->v[d][at(s, 2.0)] == 0);
    CHECK(s->v[d][at(s, 2.01)] == 1);
    CHECK(s->v[f][at(s, 2.01)] == 0);
    CHECK_NEAR(s->v[Tb][at(s, 3.0)], ct(n), 1e-9);
    CHECK_NEAR(s->v[m][at(s, 3.0)], 2.0 * F(n, ct(n)), 1e-14);
    const double t0 = longcut ? 8 : 4;
    CHECK(s->v[d][at(s, t0)] == 1 && s->v[d][at(s, t0 + 0.01)] == 0);
    const double dt[] = {0.01, 0.5, 1.5, 2.9, 3.5, 5.0};
    for (int i = 0; i < 6; i++) {
      long k = at(s, t0 + dt[i]);
      double base = Fw(w, s->v[Tb][k]);
      double mult = longcut ? 1 + 0.3 * fmax(0, 1 - dt[i] / 3) : 1;
      CHECK_NEAR(s->v[f][k] / base, mult, 1e-9);
    }
    ts_free(s);
  }
  /* below dfco_speed (900 rpm < 1000 rpm) there is no cut */
  ts_sim *s = load(diagram(5.0, "", CONST("w", "900*pi/30") CONST("p", "0") WIRE("w", "eng.w")
                                        WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int d = ts_trace(s, "eng.dfco", 0), f = ts_trace(s, "eng.fuel", 0);
  CHECK(run(s) == 0);
  CHECK(ts_last(s, d) == 0 && ts_last(s, f) > 0);
  ts_free(s);
}

/* Attach points for effects: fuel_adj scales fuel (and m_fuel) by 1 + fuel_adj, at least 0,
 * and may be computed from the engine's own signals (no loop); dfco_dw / dfco_dt move the
 * DFCO enable and exit speeds and the delay. */
static void effect_inputs(void) {
  const double n = 2000, T = ct(n) + 0.3 * (wot(n) - ct(n));
  const char *adj[] = {"0.1", "-0.25", "-3"};
  const double mult[] = {1.1, 0.75, 0.0};
  for (int i = 0; i < 3; i++) {
    char body[512];
    snprintf(body, sizeof body,
             CONST("w", "2000*pi/30") CONST("p", "0.3") CONST("a", "%s")
             WIRE("w", "eng.w") WIRE("p", "eng.pedal") WIRE("a", "eng.fuel_adj"), adj[i]);
    ts_sim *s = load(diagram(2.0, "<param name='dfco' value='false'/>", "%s", body));
    CHECK(s != NULL);
    if (!s) return;
    int f = ts_trace(s, "eng.fuel", 0), m = ts_trace(s, "eng.m_fuel", 0),
        Ef = ts_trace(s, "eng.E_fuel", 0), Tb = ts_trace(s, "eng.T_brake", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(ts_last(s, f), mult[i] * F(n, T), 1e-15);
    CHECK_NEAR(ts_last(s, m), mult[i] * F(n, T) * 2.0, 1e-13); /* steady from t = 0 */
    CHECK_NEAR(ts_last(s, Ef), LHV * ts_last(s, m), 1e-6);
    CHECK_NEAR(ts_last(s, Tb), T, 1e-9); /* torque untouched */
    ts_free(s);
  }
  /* fuel_adj from the engine's own torque and running flag: no algebraic loop */
  ts_sim *s = load(diagram(1.0, "<param name='dfco' value='false'/>",
                           CONST("w", "2000*pi/30") CONST("p", "0.3")
                           "<block name='k' type='product'/>"
                           "<block name='g' type='gain'><param name='k' value='0.001'/></block>"
                           WIRE("w", "eng.w") WIRE("p", "eng.pedal") WIRE("eng.T_brake", "k.u1")
                           WIRE("eng.running", "k.u2") WIRE("k", "g") WIRE("g", "eng.fuel_adj")));
  CHECK(s != NULL);
  if (s) {
    int f = ts_trace(s, "eng.fuel", 0);
    CHECK(run(s) == 0);
    CHECK_NEAR(ts_last(s, f), (1 + 0.001 * T) * F(n, T), 1e-15);
    ts_free(s);
  }
  /* dfco_dt: the pedal lifts at 0 s (2000 rpm held): the cut comes after 2 s + dfco_dt */
  const char *dts[] = {"1.5", "-0.5", "-5"};
  const double tcut[] = {3.5, 1.5, 0.0};
  for (int i = 0; i < 3; i++) {
    char body[512];
    snprintf(body, sizeof body,
             CONST("w", "2000*pi/30") CONST("p", "0") CONST("dt", "%s")
             WIRE("w", "eng.w") WIRE("p", "eng.pedal") WIRE("dt", "eng.dfco_dt"), dts[i]);
    s = load(diagram(5.0, "<param name='transient_k' value='0'/>", "%s", body));
    CHECK(s != NULL);
    if (!s) return;
    int d = ts_trace(s, "eng.dfco", 0);
    CHECK(run(s) == 0);
    if (tcut[i] > 0) CHECK(s->v[d][at(s, tcut[i])] == 0);
    CHECK(s->v[d][at(s, tcut[i] + 0.01)] == 1); /* decided at tcut, output from the next step */
    ts_free(s);
  }
  /* dfco_dw: at 900 rpm (below dfco_speed 1000 rpm) no cut; with -200 rpm (enable 800 rpm) a
   * cut after the delay; the speed then falling to 750 rpm at 4 s ends it only without the
   * offset on the exit speed (900 - 200 = 700 rpm: still cutting). idle_kp 10 keeps the idle
   * governor out of the way above 673 rpm (it adds torque below idle + CT/idle_kp). With
   * -2000 rpm both speeds sit at their floor, stall_speed 150 rpm. */
  const char *dws[] = {"0", "-200*pi/30", "-2000*pi/30"};
  for (int i = 0; i < 3; i++) {
    char body[768];
    snprintf(body, sizeof body,
             STEP("w", "4", "900*pi/30", "750*pi/30") CONST("p", "0") CONST("dw", "%s")
             WIRE("w", "eng.w") WIRE("p", "eng.pedal") WIRE("dw", "eng.dfco_dw"), dws[i]);
    s = load(diagram(6.0, "<param name='transient_k' value='0'/><param name='idle_kp' value='10'/>",
                     "%s", body));
    CHECK(s != NULL);
    if (!s) return;
    int d = ts_trace(s, "eng.dfco", 0);
    CHECK(run(s) == 0);
    if (i == 0) {
      CHECK(s->v[d][at(s, 3.0)] == 0 && ts_last(s, d) == 0);
    } else {
      CHECK(s->v[d][at(s, 2.0)] == 0 && s->v[d][at(s, 2.01)] == 1);
      CHECK(s->v[d][at(s, 5.0)] == 1); /* 750 rpm > exit 700 rpm (or 150 rpm) */
    }
    ts_free(s);
  }
  /* a positive offset: at 1100 rpm (above dfco_speed) no cut with +200 rpm (enable 1200 rpm) */
  s = load(diagram(4.0, "<param name='transient_k' value='0'/>",
                   CONST("w", "1100*pi/30") CONST("p", "0") CONST("dw", "200*pi/30")
                   WIRE("w", "eng.w") WIRE("p", "eng.pedal") WIRE("dw", "eng.dfco_dw")));
  CHECK(s != NULL);
  if (s) {
    int d = ts_trace(s, "eng.dfco", 0);
    CHECK(run(s) == 0);
    CHECK(ts_last(s, d) == 0);
    ts_free(s);
  }
}

/* Torque reduction: torque drops at once, fuel does not; never below CT. */
static void torque_reduction(void) {
  ts_sim *s = load(diagram(3.0, "",
                           CONST("w", "2500*pi/30") CONST("p", "0.5") CONST("acc", "10")
                               STEP("r1", "1", "0", "30") STEP("r2", "2", "0", "500")
                           "<block name='r' type='sum'/>" WIRE("r1", "r.u1") WIRE("r2", "r.u2")
                               WIRE("w", "eng.w") WIRE("p", "eng.pedal") WIRE("r", "eng.T_red")
                                   WIRE("acc", "eng.T_acc")));
  CHECK(s != NULL);
  if (!s) return;
  int T = ts_trace(s, "eng.T", 0), Tb = ts_trace(s, "eng.T_brake", 0),
      f = ts_trace(s, "eng.fuel", 0);
  CHECK(run(s) == 0);
  const double n = 2500, Td = ct(n) + 0.5 * (wot(n) - ct(n));
  CHECK_NEAR(s->v[Tb][at(s, 0.99)], Td, 1e-9);
  CHECK_NEAR(s->v[T][at(s, 0.99)], Td - 10, 1e-9);
  CHECK_NEAR(s->v[Tb][at(s, 1.0)], Td - 30, 1e-9);
  CHECK_NEAR(s->v[T][at(s, 1.5)], Td - 40, 1e-9);
  CHECK_NEAR(s->v[Tb][at(s, 2.5)], ct(n), 1e-9);
  for (double t = 0.5; t < 3; t += 0.5) CHECK_NEAR(s->v[f][at(s, t)], F(n, Td), 1e-15);
  ts_free(s);
}

/* CDA: two-map interpolation where the CDA map allows, penalty pulses at transitions. */
static void cda(void) {
  write_map("cda.csv", 1000, 4000, 0.6, 100);
  const double n = 2000, wt = wot(n), c0 = ct(n);
  const double p1 = 0.4, T1 = c0 + p1 * (wt - c0); /* 55.2: inside (<= 100 - 5) */
  ts_sim *s = load(diagram(6.0, "<param name='map_cda' value='cda.csv'/>"
                                "<param name='cda_fraction' value='0.5'/>",
                           CONST("w", "2000*pi/30") STEP("p", "2", "0.4", "0.8")
                               WIRE("w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int f = ts_trace(s, "eng.fuel", 0), Tb = ts_trace(s, "eng.T_brake", 0);
  CHECK(run(s) == 0);
  const double mix = 0.5 + 0.5 * 0.6;
  /* entered at the first step: penalty 1 + 0.5 * 0.1 for 0.5 s, then the mix */
  CHECK_NEAR(s->v[f][at(s, 0.2)], F(n, T1) * mix * 1.05, 1e-15);
  CHECK_NEAR(s->v[f][at(s, 0.5)], F(n, T1) * mix * 1.05, 1e-15);
  CHECK_NEAR(s->v[f][at(s, 0.51)], F(n, T1) * mix, 1e-15);
  CHECK_NEAR(s->v[f][at(s, 1.5)], F(n, T1) * mix, 1e-15);
  /* the pedal step takes the torque above 100 N*m: the exit step, penalised for 0.5 s */
  long kx = -1;
  for (long k = at(s, 2.0); k < s->n && kx < 0; k++)
    if (s->v[Tb][k] > 100) kx = k;
  CHECK(kx > 0);
  if (kx > 0) {
    const double Tm = s->v[Tb][kx - 1], Tx = s->v[Tb][kx + 1];
    /* the transient multiplier is on here: compare ratios to the base maps */
    double r_in = s->v[f][kx - 1] / (Fw(rpm(n), Tm) * mix);
    double r_out = s->v[f][kx + 1] / Fw(rpm(n), Tx);
    double r_after = s->v[f][kx + 60] / Fw(rpm(n), s->v[Tb][kx + 60]);
    CHECK(r_in >= 1 && r_in <= 1.03 + 1e-12);
    CHECK(r_out >= 1.05 && r_out <= 1.05 * 1.03 + 1e-12);
    CHECK(r_after >= 1 && r_after < 1.03 + 1e-12);
  }
  CHECK_NEAR(ts_last(s, f) / F(n, ct(n) + 0.8 * (wt - c0)), 1, 1e-4);
  ts_free(s);
  /* outside the CDA map's speeds (4500 rpm > 4000): the base map only */
  s = load(diagram(1.0, "<param name='map_cda' value='cda.csv'/>",
                   CONST("w", "4500*pi/30") CONST("p", "0.4") WIRE("w", "eng.w")
                       WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  f = ts_trace(s, "eng.fuel", 0);
  CHECK(run(s) == 0);
  CHECK_NEAR(ts_last(s, f), F(4500, ct(4500) + 0.4 * (wot(4500) - ct(4500))), 1e-15);
  ts_free(s);
}

/* Transient multiplier: > 1 while the power changes, at most 1 + cap, 1 at steady state. */
static void transient(void) {
  ts_sim *s = load(diagram(10.0, "",
                           CONST("w", "2000*pi/30") STEP("p", "1", "0.2", "0.9")
                               WIRE("w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  int f = ts_trace(s, "eng.fuel", 0), Tb = ts_trace(s, "eng.T_brake", 0);
  CHECK(run(s) == 0);
  const double w = rpm(2000);
  double rmax = 0, rmin = 2;
  for (long k = 0; k < s->n; k++) {
    double r = s->v[f][k] / Fw(w, s->v[Tb][k]);
    rmax = tl_max(rmax, r);
    rmin = tl_min(rmin, r);
  }
  CHECK_NEAR(rmin, 1, 1e-12);
  CHECK(rmax > 1.02 && rmax <= 1.03 + 1e-12);
  CHECK_NEAR(s->v[f][at(s, 0.9)] / Fw(w, s->v[Tb][at(s, 0.9)]), 1, 1e-12);
  CHECK_NEAR(ts_last(s, f) / Fw(w, ts_last(s, Tb)), 1, 1e-6);
  CHECK(s->v[f][at(s, 3)] / Fw(w, s->v[Tb][at(s, 3)]) < rmax);
  ts_free(s);
  /* below the cap: 1 + k |P - P_f| / tau / P_max, with P_f the power P = T w filtered by
   * tau = 0.5 s (rebuilt here from the trace, P linear within each step), P_max = WOT power at
   * 6000 rpm; the row at t = 0 precedes the steady start of the first update) */
  s = load(diagram(4.0, "", CONST("w", "2000*pi/30") STEP("p", "1", "0.2", "0.25")
                                WIRE("w", "eng.w") WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  f = ts_trace(s, "eng.fuel", 0);
  Tb = ts_trace(s, "eng.T_brake", 0);
  CHECK(run(s) == 0);
  const double tau = 0.5, h = 0.01, pmax = wot(6000) * rpm(6000), a = exp(-h / tau);
  double pf = s->v[Tb][1] * w, worst = 0, peak = 0;
  for (long k = 2; k < s->n; k++) {
    const double p0 = s->v[Tb][k - 1] * w, p1 = s->v[Tb][k] * w, sl = (p1 - p0) / h;
    pf = p1 - sl * tau + (pf - p0 + sl * tau) * a;
    const double excess = 0.5 * fabs(p1 - pf) / tau / pmax;
    const double got = s->v[f][k] / Fw(w, s->v[Tb][k]) - 1;
    worst = tl_worst(worst, fabs(got - excess));
    peak = tl_max(peak, got);
  }
  CHECK(peak > 0.003 && peak < 0.03); /* a real effect, below the cap */
  CHECK(worst < 1e-3 * peak);
  ts_free(s);
}

/* Energy: E_fuel = lhv m_fuel; E_brake = integral of T_brake w (against an integrator of the
 * product); the driveline balance closes with the load's work and the kinetic energy. */
static void energy(void) {
  ts_sim *s = load(diagram(14.0, "",
                           "<block name='clk' type='clock'/>"
                           "<block name='p' type='lookup'>"
                           "<param name='bp1' value='[0 1 1.5 5 5.5 10 10.5 14]'/>"
                           "<param name='table' value='[0 0 0.5 0.5 0 0 0.3 0.3]'/></block>"
                           CONST("acc", "5") CONST("drag", "0.1")
                           "<block name='load' type='rotating_load'><param name='J' value='2'/>"
                           "<param name='w0' value='700*pi/30'/></block>"
                           "<block name='Tl' type='product'/>"
                           "<block name='Pb' type='product'/><block name='Eb' type='integrator'/>"
                           "<block name='Pa' type='product'/><block name='Ea' type='integrator'/>"
                           WIRE("clk", "p.u1") WIRE("p", "eng.pedal") WIRE("acc", "eng.T_acc")
                           WIRE("eng.T", "load.T") WIRE("eng.J", "load.J") WIRE("load.w", "eng.w")
                           WIRE("drag", "Tl.u1") WIRE("load.w", "Tl.u2") WIRE("Tl", "load.T_load")
                           WIRE("eng.T_brake", "Pb.u1") WIRE("load.w", "Pb.u2") WIRE("Pb", "Eb")
                           WIRE("acc", "Pa.u1") WIRE("load.w", "Pa.u2") WIRE("Pa", "Ea")));
  CHECK(s != NULL);
  if (!s) return;
  int m = ts_trace(s, "eng.m_fuel", 0), Ef = ts_trace(s, "eng.E_fuel", 0),
      Eb = ts_trace(s, "eng.E_brake", 0), Ebi = ts_trace(s, "Eb", 0), Ea = ts_trace(s, "Ea", 0),
      El = ts_trace(s, "load.E", 0), w = ts_trace(s, "load.w", 0), d = ts_trace(s, "eng.dfco", 0);
  CHECK(run(s) == 0);
  double dmax = 0;
  for (long k = 0; k < s->n; k++) {
    CHECK_NEAR(s->v[Ef][k], LHV * s->v[m][k], 1e-9 * fmax(1, s->v[Ef][k]));
    dmax = tl_max(dmax, s->v[d][k]);
  }
  CHECK(dmax == 1); /* the pedal release at 6 s cuts fuel */
  CHECK(ts_last(s, m) > 0);
  CHECK_NEAR(ts_last(s, Eb), ts_last(s, Ebi), 1e-9 * fabs(ts_last(s, Ebi)));
  const double J = 0.2 + 2, w0 = rpm(700), w1 = ts_last(s, w);
  const double dKE = 0.5 * J * (w1 * w1 - w0 * w0);
  const double bal = ts_last(s, Eb) - ts_last(s, Ea) - ts_last(s, El) - dKE;
  CHECK(fabs(bal) < 1e-6 * ts_last(s, Eb));
  /* engine efficiency is plausible for the synthetic map */
  CHECK(ts_last(s, Eb) > 0.05 * ts_last(s, Ef) && ts_last(s, Eb) < 0.5 * ts_last(s, Ef));
  ts_free(s);
}

/* Start/stop: on = 0 stops fuelling, the drag brings the engine to rest (zero torque at zero
 * speed); a starter torque through T_acc restarts it at start_speed; a heavy load stalls it. */
static void start_stop(void) {
  ts_sim *s = load(diagram(16.0, "",
                           CONST("p", "0") STEP("on1", "1", "1", "0") STEP("on2", "5", "0", "1")
                           "<block name='on' type='sum'/>"
                           STEP("c1", "5", "0", "-40") STEP("c2", "5.5", "0", "40")
                           "<block name='acc' type='sum'/>"
                           STEP("k", "12", "0", "3") "<block name='L' type='product'/>"
                           "<block name='load' type='rotating_load'><param name='J' value='0.05'/>"
                           "<param name='w0' value='650*pi/30'/></block>"
                           WIRE("on1", "on.u1") WIRE("on2", "on.u2") WIRE("c1", "acc.u1")
                           WIRE("c2", "acc.u2") WIRE("on", "eng.on") WIRE("acc", "eng.T_acc")
                           WIRE("p", "eng.pedal") WIRE("k", "L.u1") WIRE("load.w", "L.u2")
                           WIRE("L", "load.T_load")
                           WIRE("eng.T", "load.T") WIRE("eng.J", "load.J")
                           WIRE("load.w", "eng.w")));
  CHECK(s != NULL);
  if (!s) return;
  int w = ts_trace(s, "load.w", 0), r = ts_trace(s, "eng.running", 0),
      f = ts_trace(s, "eng.fuel", 0), Tb = ts_trace(s, "eng.T_brake", 0),
      m = ts_trace(s, "eng.m_fuel", 0);
  CHECK(run(s) == 0);
  /* stopped by the update at 1.0 s (logged from the next step) */
  CHECK(s->v[r][at(s, 1.0)] == 1 && s->v[r][at(s, 1.01)] == 0);
  CHECK(s->v[f][at(s, 1.01)] == 0);
  CHECK_NEAR(s->v[m][at(s, 4.9)], s->v[m][at(s, 1.01)], 0);
  CHECK(s->v[w][at(s, 4.99)] < rpm(10) && s->v[w][at(s, 4.99)] >= 0);
  CHECK(fabs(s->v[Tb][at(s, 4.99)]) < 1.0);
  /* cranking from 5 s: fires on reaching 200 rpm, then idles */
  long kf = -1;
  for (long k = at(s, 5.0); k < s->n && kf < 0; k++)
    if (s->v[r][k] == 1) kf = k;
  CHECK(kf > at(s, 5.0) && kf < at(s, 5.5));
  if (kf > 0) { /* decided at the step before */
    CHECK(s->v[w][kf - 1] >= rpm(200) && s->v[w][kf - 2] < rpm(200));
    CHECK(s->v[f][kf] > 0);
  }
  CHECK_NEAR(s->v[w][at(s, 11.9)], rpm(650), rpm(2));
  /* a viscous load of 3 N*m*s/rad from 12 s (~200 N*m at idle, above WOT) stalls it */
  CHECK(ts_last(s, r) == 0 && ts_last(s, f) == 0);
  CHECK(fabs(ts_last(s, w)) < rpm(10));
  ts_free(s);
  /* speed 0 at the start: not running, no fuel, zero torque */
  s = load(diagram(0.5, "", CONST("w", "0") CONST("p", "0.5") WIRE("w", "eng.w")
                                WIRE("p", "eng.pedal")));
  CHECK(s != NULL);
  if (!s) return;
  r = ts_trace(s, "eng.running", 0);
  f = ts_trace(s, "eng.fuel", 0);
  int T = ts_trace(s, "eng.T", 0);
  CHECK(run(s) == 0);
  CHECK(ts_last(s, r) == 0 && ts_last(s, f) == 0 && ts_last(s, T) == 0);
  ts_free(s);
}

/* ---- errors ------------------------------------------------------------------------------- */

static const char *load_error(const char *params) {
  static char msg[BD_ERR_MAX];
  ts_sim *s = ts_load_in(tmpdir, diagram(1, params, CONST("w", "100") WIRE("w", "eng.w")
                                                        WIRE("w", "eng.pedal")),
                         NULL);
  if (s) {
    ts_free(s);
    return "(loads)";
  }
  snprintf(msg, sizeof msg, "%s", ts_last_error);
  return msg;
}

/* The error of a map file with text, as the engine's map. */
static const char *map_error(const char *text) {
  write_file("bad.csv", text);
  return load_error("<param name='map' value='bad.csv'/>");
}

static void errors(void) {
  CHECK_HAS(load_error(""), "(loads)");
  CHECK_HAS(load_error("<param name='map' value='nosuch.csv'/>"), "nosuch.csv");
  const char *hdr = "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n";
  char t[1024];
  /* no units on speed */
  CHECK_HAS(map_error("speed,torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n1000,0,1,100,-20\n"),
            "bad.csv:1: column 'speed' needs a unit of angular speed in its header");
  CHECK_HAS(map_error("speed[rpm],torque[N*m],fuel[kg],wot[N*m],ct[N*m]\n1000,0,1,100,-20\n"),
            "column 'fuel[kg]' needs a unit of mass flow");
  CHECK_HAS(map_error("speed[rpm],torque[N*m],fuel[g/s],wot[N*m]\n1000,0,1,100\n"),
            "missing column 'ct'");
  /* incomplete grid (the shared CSV grid loader) */
  snprintf(t, sizeof t, "%s1000,-50,1,100,-20\n1000,150,2,100,-20\n3000,-50,1,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "incomplete grid: no row for (speed[rpm]=3000, torque[N*m]=150)");
  CHECK_HAS(map_error(t), "(read by block 'eng'");
  /* wot differs within a speed */
  snprintf(t, sizeof t, "%s1000,-50,1,100,-20\n1000,150,2,101,-20\n3000,-50,1,120,-30\n"
           "3000,150,9,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:3: wot[N*m] is 101 here but 100 on line 2, at the same speed "
                          "(speed[rpm]=1000); it must depend on speed only");
  /* wot below ct */
  snprintf(t, sizeof t, "# lhv_MJ_per_kg=42.67\n%s1000,-50,1,-30,-20\n1000,150,2,-30,-20\n"
           "3000,-50,1,120,-30\n3000,150,9,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:3: at speed[rpm]=1000, wot (-30) is not above ct (-20)");
  /* torque grid short of the envelope */
  snprintf(t, sizeof t, "# lhv_MJ_per_kg=42.67\n%s1000,-10,1,100,-20\n1000,150,2,100,-20\n"
           "3000,-10,1,120,-30\n3000,150,9,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "the envelope ct..wot (-20..100) is outside the torque grid (-10..150)");
  /* fuel cells that are negative, absurdly large or too small for the power: refused, naming
   * the row and column (one validation with alphasim map plot: bk_engine_map_check) */
  snprintf(t, sizeof t, "# lhv_MJ_per_kg=42.67\n%s1000,-50,1,100,-20\n1000,150,2,100,-20\n"
           "3000,-50,-0.5,120,-30\n3000,150,9,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:5: column 3 (fuel[g/s]): -0.5 is out of range (a fuel rate "
                          "must be in 0..1000)");
  snprintf(t, sizeof t, "# lhv_MJ_per_kg=42.67\n%s1000,-50,1,100,-20\n1000,150,2,100,-20\n"
           "3000,-50,1,120,-30\n3000,150,1e6,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:6: column 3 (fuel[g/s]): 1000000 is out of range");
  snprintf(t, sizeof t, "# lhv_MJ_per_kg=42.67\n%s1000,-50,1,100,-20\n1000,150,2,100,-20\n"
           "3000,-50,1,120,-30\n3000,150,0.01,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:6: column 3 (fuel[g/s]): 0.01 at speed[rpm]=3000, "
                          "torque[N*m]=150 is a brake efficiency of 1.1e+04 % (above 50 %");
  snprintf(t, sizeof t, "%s1000,-50,1,100,-20\n1000,150,2,100,-20\n3000,-50,1,120,-30\n"
           "-3000,150,9,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:5: column 1 (speed[rpm]): -3000 is out of range (a speed must "
                          "be in 0..20000)");
  snprintf(t, sizeof t, "%s1000,-50,1,100,-20\n1000,150,2,100,-20\n3000,-50,1,120,-30\n"
           "3000,150,9,1e5,-30\n", hdr);
  CHECK_HAS(map_error(t), "bad.csv:5: column 4 (wot[N*m]): 100000 is out of range");
  /* the efficiency check uses the block's lhv when given */
  write_file("bad.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n"
             "1000,-50,1,100,-20\n1000,150,2,100,-20\n3000,-50,1,120,-30\n3000,150,1,120,-30\n");
  CHECK_HAS(load_error("<param name='map' value='bad.csv'/><param name='lhv' value='43e6'/>"),
            "bad.csv:5: column 3 (fuel[g/s]): 1 at speed[rpm]=3000");
  /* no lhv anywhere; a bad lhv comment */
  snprintf(t, sizeof t, "%s1000,-50,1,100,-20\n1000,150,2,100,-20\n3000,-50,1,120,-30\n"
           "3000,150,9,120,-30\n", hdr);
  CHECK_HAS(map_error(t), "parameter 'lhv': not given, and");
  char t2[1200];
  snprintf(t2, sizeof t2, "# lhv=42.67\n%s", t);
  CHECK_HAS(map_error(t2), "bad.csv:1: lhv: the key needs a unit of energy per mass");
  snprintf(t2, sizeof t2, "# source\n# lhv_MJ_per_kg=abc\n%s", t);
  CHECK_HAS(map_error(t2), "bad.csv:2: lhv_MJ_per_kg=abc: not a positive number");
  write_file("bad.csv", t);
  CHECK_HAS(load_error("<param name='map' value='bad.csv'/><param name='lhv' value='43e6'/>"),
            "(loads)");
  /* parameters */
  CHECK_HAS(load_error("<param name='tau_air' value='0'/>"), "parameter 'tau_air': must be > 0");
  CHECK_HAS(load_error("<param name='tau_boost' value='0.001'/>"),
            "parameter 'tau_boost': 0.001 s is below half the solver step (0.01 s)");
  CHECK_HAS(load_error("<param name='J' value='-1'/>"), "parameter 'J': must be >= 0");
  CHECK_HAS(load_error("<param name='stall_speed' value='300[rpm]'/>"),
            "parameter 'stall_speed': must be <= start_speed");
  CHECK_HAS(load_error("<param name='start_speed' value='700[rpm]'/>"),
            "parameter 'start_speed': must be below idle_speed");
  CHECK_HAS(load_error("<param name='dfco_exit_speed' value='1200[rpm]'/>"),
            "parameter 'dfco_exit_speed': must be <= dfco_speed");
  CHECK_HAS(load_error("<param name='refuel_mult' value='0.5'/>"),
            "parameter 'refuel_mult': must be >= 1");
  CHECK_HAS(load_error("<param name='cda_fraction' value='0.5'/>"),
            "parameter 'cda_fraction': cylinder deactivation needs map_cda");
  CHECK_HAS(load_error("<param name='map_cda' value='cda.csv'/><param name='cda_fraction' "
                       "value='1.5'/>"),
            "parameter 'cda_fraction': must be in 0..1");
  CHECK_HAS(load_error("<param name='na_speed' value='[1 2 3]'/><param name='na_torque' "
                       "value='[100 120]'/>"),
            "parameter 'na_speed': 3 breakpoints for 2 na_torque values");
  CHECK_HAS(load_error("<param name='na_speed' value='[2 1]'/><param name='na_torque' "
                       "value='[100 120]'/>"),
            "parameter 'na_speed': breakpoints must be strictly increasing");
  CHECK_HAS(load_error("<param name='idle_speed' value='0'/>"),
            "parameter 'idle_speed': must be > 0");
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_engine_XXXXXX");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 99;
  }
  write_map("map.csv", 500, 6000, 1, 0);
  steady_state();
  resized();
  lag_na();
  lag_boost();
  idle();
  dfco();
  effect_inputs();
  torque_reduction();
  cda();
  transient();
  energy();
  start_stop();
  errors();
  const char *files[] = {"map.csv", "cda.csv", "bad.csv", "neg.csv"};
  for (int i = 0; i < 4; i++) {
    char p[128];
    snprintf(p, sizeof p, "%s/%s", tmpdir, files[i]);
    unlink(p);
  }
  rmdir(tmpdir);
  return tl_done("test_engine");
}
