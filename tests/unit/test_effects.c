/* test_effects.c: the effect blocks (blocks/effects/) against hand-computed values: constants,
 * loads, cold start (coldness, both time constants, running time, energy basis), transient
 * enrichment on a power ramp, the DFCO refuel, upshift and neutral idle timers, errors, and the
 * time-based effects wired to an engine. */
#include <assert.h>
#include <stdarg.h>

#include "testlib.h"
#include "testblk.h"

#define RPM (2 * M_PI / 60)

static char xml[1 << 15];

/* printf into the shared xml buffer */
static const char *fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
static const char *fmt(const char *f, ...) {
  va_list ap;
  va_start(ap, f);
  vsnprintf(xml, sizeof xml, f, ap);
  va_end(ap);
  return xml;
}

/* A piecewise-constant signal `name`: v0, changing by d[i] from major step time t[i] on (step
 * blocks summed). Returns XML in buf. */
static const char *pw(char *buf, size_t n, const char *name, double v0, int k, const double *t,
                      const double *d) {
  size_t l = (size_t)snprintf(buf, n, "<block name='%s_0' type='constant'><param name='value' "
                              "value='%.17g'/></block>", name, v0);
  char signs[16] = "+";
  assert(k < (int)sizeof signs - 1);
  for (int i = 0; i < k; i++) {
    l += (size_t)snprintf(buf + l, n - l, "<block name='%s_%d' type='step'><param name='time' "
                          "value='%.17g'/><param name='after' value='%.17g'/></block>",
                          name, i + 1, t[i], d[i]);
    strcat(signs, "+");
  }
  l += (size_t)snprintf(buf + l, n - l, "<block name='%s' type='sum'><param name='signs' "
                        "value='%s'/></block>", name, signs);
  for (int i = 0; i <= k; i++)
    l += (size_t)snprintf(buf + l, n - l, "<wire from='%s_%d' to='%s.u%d'/>", name, i, name,
                          i + 1);
  return buf;
}

/* Load and run x, tracing the signals (NULL-terminated); NULL (and a failed check) on error. */
static ts_sim *run_traced(const char *x, const char *const *sig, int *idx) {
  ts_sim *s = ts_load_ok(x);
  if (!s) return NULL;
  for (int i = 0; sig[i]; i++) {
    idx[i] = ts_trace(s, sig[i], 0);
    CHECK(idx[i] >= 0);
    if (idx[i] < 0) fprintf(stderr, "no signal %s\n", sig[i]);
  }
  if (!ts_run_ok(s)) {
    ts_free(s);
    return NULL;
  }
  return s;
}

/* largest |value| of traced signal i over the run */
static double max_abs(const ts_sim *s, int i) {
  double m = 0;
  for (long k = 0; k < s->n; k++) m = tl_worst(m, fabs(s->v[i][k]));
  return m;
}

/* ---- constant effects --------------------------------------------------------------------- */

static const char *one(const char *type, const char *params) {
  return fmt("<diagram format='1'><solver stop='0.05'/><block name='x' type='%s'>%s</block>"
             "</diagram>", type, params);
}

static void constants(void) {
  CHECK_NEAR(tb_value(one("mass_offset", ""), "x.m"), 100, 0);
  CHECK_NEAR(tb_value(one("mass_offset", "<param name='dm' value='-250'/>"), "x.m"), -250, 0);
  CHECK_NEAR(tb_value(one("mass_offset", "<param name='dm' value='500' unit='lb'/>"), "x.m"),
             500 * 0.45359237, 1e-12);
  CHECK_NEAR(tb_value(one("road_grade", ""), "x.grade"), 0.005, 0);
  CHECK_NEAR(tb_value(one("road_grade", "<param name='grade' value='-0.02'/>"), "x.grade"), -0.02,
             0);
  CHECK_NEAR(tb_value(one("tc_slip", ""), "x.slip"), 30 * RPM, 1e-15);
  CHECK_NEAR(tb_value(one("tc_slip", "<param name='slip' value='50[rpm]'/>"), "x.slip"),
             50 * RPM, 1e-15);
  CHECK_NEAR(tb_value(one("tire_slip", ""), "x.gain"), 0.5, 0);
  CHECK_NEAR(tb_value(one("tire_slip", "<param name='gain' value='2'/>"), "x.gain"), 2, 0);
  CHECK_NEAR(tb_value(one("shift_speed", ""), "x.dw"), 100 * RPM, 1e-15);
  CHECK_NEAR(tb_value(one("shift_speed", "<param name='dw' value='-300[rpm]'/>"), "x.dw"),
             -300 * RPM, 1e-14);
  CHECK_NEAR(tb_value(one("dfco_window", ""), "x.dw"), -200 * RPM, 1e-14);
  CHECK_NEAR(tb_value(one("dfco_window", ""), "x.dt"), -1, 0);
  CHECK_NEAR(tb_value(one("dfco_window", "<param name='dt' value='3'/>"), "x.dt"), 3, 0);
  /* the customary-unit bounds are exact: 1000 rpm and -600 rpm load, a hair beyond does not */
  CHECK_NEAR(tb_value(one("shift_speed", "<param name='dw' value='1000[rpm]'/>"), "x.dw"),
             1000 * RPM, 1e-12);
  CHECK_NEAR(tb_value(one("dfco_window", "<param name='dw' value='-600' unit='rpm'/>"), "x.dw"),
             -600 * RPM, 1e-12);
  CHECK_NEAR(tb_value(one("tc_slip", "<param name='slip' value='200[rpm]'/>"), "x.slip"),
             200 * RPM, 1e-12);
  CHECK_HAS(ts_error(one("shift_speed", "<param name='dw' value='1000.001[rpm]'/>")),
            "parameter 'dw': 104.72 is outside its range -62.8319..104.72 (SI units: rad/s)");
  CHECK_HAS(ts_error(one("tc_slip", "<param name='slip' value='-1[rpm]'/>")),
            "parameter 'slip': -0.10472 is outside its range 0..20.944");
}

/* Every calibratable parameter has a range containing its default (the loader checks the
 * default too, so each type loads with its defaults), and each type's outputs are finite. */
static void ranges(void) {
  int n = 0;
  for (int i = 0; bk_registry[i]; i++) {
    const bd_type *t = bk_registry[i];
    if (strcmp(t->category, "effect")) continue;
    n++;
    for (int p = 0; p < t->n_params; p++) {
      const bd_param_desc *d = &t->params[p];
      if (d->kind != BD_REAL) continue;
      /* spin_loss's w_ref is a scale, not calibrated */
      const int scale = !strcmp(t->name, "spin_loss") && !strcmp(d->name, "w_ref");
      if (!scale && !bd_param_has_range(d))
        fprintf(stderr, "%s.%s has no range\n", t->name, d->name);
      CHECK(scale || bd_param_has_range(d));
      CHECK(d->def != NULL);
      if (bd_param_has_range(d)) CHECK(d->min < d->max);
    }
    /* with its defaults and every input at 1, the type loads, runs and gives finite outputs */
    char body[4096] = "";
    size_t l = 0;
    for (int k = 0; k < t->n_in; k++)
      l += (size_t)snprintf(body + l, sizeof body - l, "<wire from='c' to='x.%s'/>",
                            t->in[k].name);
    ts_sim *s = ts_load_ok(fmt("<diagram format='1'><solver stop='1'/><block name='c' "
                               "type='constant'><param name='value' value='1'/></block>"
                               "<block name='x' type='%s'/>%s</diagram>", t->name, body));
    if (!s) continue;
    int ix[4];
    char sig[64];
    for (int k = 0; k < t->n_out && k < 4; k++) {
      snprintf(sig, sizeof sig, "x.%s", t->out[k].name);
      ix[k] = ts_trace(s, sig, 0);
      CHECK(ix[k] >= 0);
    }
    if (ts_run_ok(s))
      for (int k = 0; k < t->n_out && k < 4; k++)
        if (ix[k] >= 0) CHECK(isfinite(ts_last(s, ix[k])));
    ts_free(s);
  }
  CHECK(n == 13);
}

/* ---- loads -------------------------------------------------------------------------------- */

static const char *load(const char *type, const char *params, const char *w, const char *run) {
  return fmt("<diagram format='1'><solver stop='0.05'/>"
             "<block name='w' type='constant'><param name='value' value='%s'/></block>%s"
             "<block name='x' type='%s'>%s</block><wire from='w' to='x.w'/>%s</diagram>",
             w,
             run ? "<block name='r' type='constant'><param name='value' value='0'/></block>" : "",
             type, params, run ? run : "");
}

static void accessory_load(void) {
  const char *p1500 = "<param name='P' value='1500'/>";
  CHECK_NEAR(tb_value(load("accessory_load", p1500, "100", NULL), "x.T"), 15, 1e-14);
  /* default 200 W at 2000 rpm */
  CHECK_NEAR(tb_value(load("accessory_load", "", "2000[rpm]", NULL), "x.T"),
             200 / (2000 * RPM), 1e-14);
  /* below w_min (300 rpm) the torque is P / w_min, also at zero speed */
  CHECK_NEAR(tb_value(load("accessory_load", p1500, "10", NULL), "x.T"), 1500 / (300 * RPM),
             1e-12);
  CHECK_NEAR(tb_value(load("accessory_load", p1500, "0", NULL), "x.T"), 1500 / (300 * RPM),
             1e-12);
  CHECK_NEAR(tb_value(load("accessory_load", "<param name='P' value='1500'/><param name='w_min' "
                           "value='50'/>", "10", NULL), "x.T"), 30, 1e-13);
  /* negative power: the model's load is too high */
  CHECK_NEAR(tb_value(load("accessory_load", "<param name='P' value='-400'/>", "100", NULL),
                      "x.T"), -4, 1e-14);
  /* engine off: no load */
  CHECK_NEAR(tb_value(load("accessory_load", p1500, "100", "<wire from='r' to='x.running'/>"),
                      "x.T"), 0, 0);
  CHECK_HAS(ts_error(load("accessory_load", "<param name='P' value='3500'/>", "100", NULL)),
            "parameter 'P': 3500 is outside its range -400..3000 (SI units: W)");
  CHECK_HAS(ts_error(load("accessory_load", "<param name='w_min' value='300' unit='rad/s'/>",
                          "100", NULL)),
            "parameter 'w_min': 300 is outside its range 10..200");
}

static void spin_loss(void) {
  /* default 1 N*m at 1000 rpm, at 200 rad/s */
  CHECK_NEAR(tb_value(load("spin_loss", "", "200", NULL), "x.T"), 200 / (1000 * RPM), 1e-14);
  CHECK_NEAR(tb_value(load("spin_loss", "<param name='T_ref' value='2'/>", "3000[rpm]", NULL),
                      "x.T"), 6, 1e-13);
  CHECK_NEAR(tb_value(load("spin_loss", "<param name='T_ref' value='-5'/><param name='w_ref' "
                           "value='100'/>", "50", NULL), "x.T"), -2.5, 1e-14);
  CHECK_NEAR(tb_value(load("spin_loss", "", "0", NULL), "x.T"), 0, 0);
  CHECK_HAS(ts_error(load("spin_loss", "<param name='w_ref' value='0'/>", "1", NULL)),
            "parameter 'w_ref': must be > 0 (got 0)");
  CHECK_HAS(ts_error(load("spin_loss", "<param name='T_ref' value='16'/>", "1", NULL)),
            "parameter 'T_ref': 16 is outside its range -5..15");
}

/* ---- cold start --------------------------------------------------------------------------- */

static double c0_of(double soak, double tau_cool) { return 1 - exp(-soak / tau_cool); }

static const char *cold(double stop, const char *params, const char *extra) {
  return fmt("<diagram format='1'><solver stop='%g'/><block name='x' type='cold_start'>%s"
             "</block>%s</diagram>", stop, params, extra ? extra : "");
}

static void cold_start(void) {
  int ix[2];
  const char *sig[] = {"x.fuel_adj", NULL};
  /* soak 0: warm, nothing at any time */
  ts_sim *s = run_traced(cold(30, "<param name='soak' value='0'/><param name='gain_cat' "
                              "value='2'/>", NULL), sig, ix);
  if (s) CHECK(max_abs(s, ix[0]) == 0);
  ts_free(s);
  /* default soak 12 h: c0 = 1 - exp(-43200/7200) = 1 - exp(-6); gain 0.3, tau 200 s */
  const double c0 = c0_of(43200, 7200);
  CHECK_NEAR(c0, 0.99752124782333362, 1e-15);
  s = run_traced(cold(400, "", NULL), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 0), c0 * 0.3, 1e-14);
    CHECK_NEAR(ts_at(s, ix[0], 200), c0 * 0.3 * exp(-1.0), 1e-12);
    CHECK_NEAR(ts_at(s, ix[0], 400), c0 * 0.3 * exp(-2.0), 1e-12);
  }
  ts_free(s);
  /* a 2 h soak: c0 = 1 - 1/e */
  CHECK_NEAR(tb_value(cold(0, "<param name='soak' value='2[h]'/>", NULL), "x.fuel_adj"),
             c0_of(7200, 7200) * 0.3, 1e-14);
  CHECK_NEAR(c0_of(7200, 7200), 1 - exp(-1.0), 0);
  /* both time constants: gain 0.2 / tau 100 s and gain_cat 3 / tau_cat 10 s */
  const char *two = "<param name='gain' value='0.2'/><param name='tau' value='100'/>"
                    "<param name='gain_cat' value='3'/><param name='tau_cat' value='10'/>";
  s = run_traced(cold(300, two, NULL), sig, ix);
  if (s) {
    const double ts[] = {0, 5, 10, 30, 100, 300};
    for (int i = 0; i < 6; i++)
      CHECK_NEAR(ts_at(s, ix[0], ts[i]),
                 c0 * (0.2 * exp(-ts[i] / 100) + 3 * exp(-ts[i] / 10)), 1e-12);
  }
  ts_free(s);
  /* running time, not clock time: off over [5, 8), so s(10) = 7; 0 while off */
  char b[4096];
  const double rt[] = {5, 8}, rd[] = {-1, 1};
  char body[8192];
  snprintf(body, sizeof body, "%s<wire from='run' to='x.running'/>",
           pw(b, sizeof b, "run", 1, 2, rt, rd));
  s = run_traced(cold(10, two, body), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 4.99), c0 * (0.2 * exp(-4.99 / 100) + 3 * exp(-4.99 / 10)), 1e-12);
    CHECK(ts_at(s, ix[0], 5) == 0);
    CHECK(ts_at(s, ix[0], 7.99) == 0);
    CHECK_NEAR(ts_at(s, ix[0], 8), c0 * (0.2 * exp(-5.0 / 100) + 3 * exp(-5.0 / 10)), 1e-12);
    CHECK_NEAR(ts_at(s, ix[0], 10), c0 * (0.2 * exp(-7.0 / 100) + 3 * exp(-7.0 / 10)), 1e-12);
  }
  ts_free(s);
  /* energy basis: E = 2 MJ + 0.1 MJ/s t, E_start = 2 MJ; the catalyst term stays on time */
  const char *en = "<param name='basis' value='energy'/><param name='gain_cat' value='1'/>";
  const char *ramp = "<block name='E' type='ramp'><param name='slope' value='1e5'/>"
                     "<param name='initial' value='2e6'/></block><wire from='E' to='x.E'/>";
  s = run_traced(cold(20, en, ramp), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 0), c0 * (0.3 + 1), 1e-14);
    CHECK_NEAR(ts_at(s, ix[0], 10), c0 * (0.3 * exp(-1e6 / 5e6) + exp(-10.0 / 20)), 1e-12);
    CHECK_NEAR(ts_at(s, ix[0], 20), c0 * (0.3 * exp(-2e6 / 5e6) + exp(-1.0)), 1e-12);
  }
  ts_free(s);
  /* E_warm given; falling E (motoring) does not warm the engine backwards: the term stays 1 */
  s = run_traced(cold(10, "<param name='basis' value='energy'/><param name='E_warm' value='1e6'/>",
                      ramp), sig, ix);
  if (s) CHECK_NEAR(ts_at(s, ix[0], 10), c0 * 0.3 * exp(-1.0), 1e-12);
  ts_free(s);
  s = run_traced(cold(10, "<param name='basis' value='energy'/>",
                      "<block name='E' type='ramp'><param name='slope' value='-1e5'/></block>"
                      "<wire from='E' to='x.E'/>"), sig, ix);
  if (s) CHECK_NEAR(ts_at(s, ix[0], 10), c0 * 0.3, 1e-14);
  ts_free(s);
  /* errors: the energy basis needs E; a gain outside its range */
  CHECK_HAS(ts_error(cold(1, "<param name='basis' value='energy'/>", NULL)),
            "parameter 'basis': 'energy' needs input 'E'");
  CHECK_HAS(ts_error(cold(1, "<param name='gain' value='3'/>", NULL)),
            "block 'x': parameter 'gain': 3 is outside its range 0..1.5");
  CHECK_HAS(ts_error(cold(1, "<param name='tau_cool' value='1[min]'/>", NULL)),
            "parameter 'tau_cool': 60 is outside its range 600..86400 (SI units: s)");
}

/* ---- transient fuel ----------------------------------------------------------------------- */

/* T = 200 N*m, w = w0 + a t: P = 200 w0 + 200 a t */
static const char *transient(double stop, const char *params, double w0, double a) {
  return fmt("<diagram format='1'><solver stop='%g'/>"
             "<block name='T' type='constant'><param name='value' value='200'/></block>"
             "<block name='w' type='ramp'><param name='slope' value='%.17g'/>"
             "<param name='initial' value='%.17g'/></block>"
             "<block name='x' type='transient_fuel'>%s</block>"
             "<wire from='w' to='x.w'/><wire from='T' to='x.T'/></diagram>",
             stop, a, w0, params);
}

static void transient_fuel(void) {
  int ix[1];
  const char *sig[] = {"x.fuel_adj", NULL};
  /* constant power: the filter starts at steady state, nothing at any time */
  ts_sim *s = run_traced(transient(2, "", 300, 0), sig, ix);
  if (s) CHECK(max_abs(s, ix[0]) == 0);
  ts_free(s);
  /* a ramp of 10 kW/s from P_f = P: (P - P_f)/tau = s (1 - exp(-t/tau)), so fuel_adj = k s
   * (1 - exp(-t/tau)) / P_ref, tending to the steady slope's 0.5 * 1e4 / 1e5 = 0.05 */
  s = run_traced(transient(5, "", 100, 50), sig, ix);
  if (s) {
    CHECK(ts_at(s, ix[0], 0) == 0);
    const double ts[] = {0.1, 0.5, 1, 5};
    for (int i = 0; i < 4; i++)
      CHECK_NEAR(ts_at(s, ix[0], ts[i]), 0.05 * (1 - exp(-ts[i] / 0.5)), 1e-10);
    CHECK_NEAR(ts_last(s, ix[0]), 0.05, 3e-6);
  }
  ts_free(s);
  /* other k, tau, P_ref: k 2, tau 1, P_ref 50 kW: 2 * 1e4 / 5e4 = 0.4 (1 - exp(-t)) */
  s = run_traced(transient(3, "<param name='k' value='2'/><param name='tau' value='1'/>"
                              "<param name='P_ref' value='50e3'/>", 100, 50), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 1), 0.4 * (1 - exp(-1.0)), 1e-10);
    CHECK_NEAR(ts_at(s, ix[0], 3), 0.4 * (1 - exp(-3.0)), 1e-10);
  }
  ts_free(s);
  /* the cap */
  s = run_traced(transient(5, "<param name='cap' value='0.02'/>", 100, 50), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 0.1), 0.05 * (1 - exp(-0.2)), 1e-10);
    CHECK_NEAR(ts_at(s, ix[0], 5), 0.02, 0);
  }
  ts_free(s);
  /* falling power: no enrichment; negative power counts as 0 */
  s = run_traced(transient(3, "", 300, -50), sig, ix);
  if (s) CHECK(max_abs(s, ix[0]) == 0);
  ts_free(s);
  s = run_traced(transient(3, "", -100, -50), sig, ix);
  if (s) CHECK(max_abs(s, ix[0]) == 0);
  ts_free(s);
  /* a filter faster than the step would be unstable */
  CHECK_HAS(ts_error(fmt("<diagram format='1'><solver step='0.5' stop='1'/>"
                         "<block name='x' type='transient_fuel'><param name='tau' value='0.2'/>"
                         "</block></diagram>")),
            "parameter 'tau': 0.2 s is below half the solver step (0.5 s)");
  CHECK_HAS(ts_error(transient(1, "<param name='tau' value='0.05'/>", 0, 0)),
            "parameter 'tau': 0.05 is outside its range 0.1..5");
}

/* ---- timers ------------------------------------------------------------------------------- */

/* block x of type with params, input port fed by a piecewise-constant signal; y integrates
 * x's first output */
static const char *timer(double stop, const char *type, const char *params, const char *port,
                         double v0, int k, const double *t, const double *d, const char *more) {
  char b[4096];
  pw(b, sizeof b, "u", v0, k, t, d);
  return fmt("<diagram format='1'><solver stop='%g'/>%s<block name='x' type='%s'>%s</block>"
             "<block name='y' type='integrator'/><wire from='u' to='x.%s'/>"
             "<wire from='x' to='y'/>%s</diagram>",
             stop, b, type, params, port, more ? more : "");
}

static void dfco_refuel(void) {
  int ix[2];
  const char *sig[] = {"x.fuel_adj", "y", NULL};
  /* a 3 s cut over [1, 4): at least t_min (2 s), so from t = 4 fuel_adj = 0.5 (1 - (t-4)/2) */
  const double t1[] = {1, 4}, d1[] = {1, -1};
  ts_sim *s = run_traced(timer(8, "dfco_refuel", "", "dfco", 0, 2, t1, d1, NULL), sig, ix);
  if (s) {
    CHECK(ts_at(s, ix[0], 3.99) == 0);
    CHECK(ts_at(s, ix[0], 4) == 0); /* logged before the update that sees the cut's end */
    CHECK_NEAR(ts_at(s, ix[0], 4.01), 0.5 * (1 - 0.01 / 2), 1e-12);
    CHECK_NEAR(ts_at(s, ix[0], 5), 0.25, 1e-12);
    CHECK_NEAR(ts_at(s, ix[0], 5.5), 0.125, 1e-12);
    CHECK_NEAR(ts_at(s, ix[0], 6), 0, 1e-12);
    CHECK(ts_at(s, ix[0], 7) == 0);
    /* the enrichment starts in the step where fuelling resumes: its area gain t_decay / 2 */
    CHECK_NEAR(ts_last(s, ix[1]), 0.5, 1e-12);
  }
  ts_free(s);
  /* a short cut (1.5 s) adds nothing */
  const double t2[] = {1, 2.5}, d2[] = {1, -1};
  s = run_traced(timer(8, "dfco_refuel", "", "dfco", 0, 2, t2, d2, NULL), sig, ix);
  if (s) {
    CHECK(max_abs(s, ix[0]) == 0);
    CHECK(ts_last(s, ix[1]) == 0);
  }
  ts_free(s);
  /* a cut of exactly t_min counts; gain 2, t_decay 4 s: area 4 */
  const double t3[] = {1, 3}, d3[] = {1, -1};
  s = run_traced(timer(10, "dfco_refuel", "<param name='gain' value='2'/><param name='t_decay' "
                       "value='4'/>", "dfco", 0, 2, t3, d3, NULL), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 4), 2 * (1 - 1.0 / 4), 1e-12);
    CHECK_NEAR(ts_last(s, ix[1]), 4, 1e-11);
  }
  ts_free(s);
  /* a cut 10 ms short of t_min does not */
  const double t4[] = {1, 2.99}, d4[] = {1, -1};
  s = run_traced(timer(8, "dfco_refuel", "", "dfco", 0, 2, t4, d4, NULL), sig, ix);
  if (s) CHECK(ts_last(s, ix[1]) == 0);
  ts_free(s);
  /* t_min 0: every cut, however short; a new cut ends the enrichment: cuts [1, 1.5) and
   * [2, 4): the first refuel runs over [1.5, 2) only, area 0.5 (1 + 0.75) / 2 * 0.5 */
  const double t5[] = {1, 1.5, 2, 4}, d5[] = {1, -1, 1, -1};
  s = run_traced(timer(4, "dfco_refuel", "<param name='t_min' value='0'/>", "dfco", 0, 4, t5,
                       d5, NULL), sig, ix);
  if (s) {
    CHECK_NEAR(ts_at(s, ix[0], 1.75), 0.5 * (1 - 0.25 / 2), 1e-12);
    CHECK(ts_at(s, ix[0], 2.01) == 0);
    CHECK_NEAR(ts_last(s, ix[1]), 0.5 * (1 + 0.75) / 2 * 0.5, 1e-12);
  }
  ts_free(s);
  /* cut already at the start: counted from the first step */
  const double t6[] = {2.5}, d6[] = {-1};
  s = run_traced(timer(6, "dfco_refuel", "", "dfco", 1, 1, t6, d6, NULL), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 0.5, 1e-12);
  ts_free(s);
}

static void upshift_fuel(void) {
  int ix[2];
  const char *sig[] = {"x.fuel_adj", "y", NULL};
  /* 2 -> 0 (at 1 s) -> 3 (at 1.5 s): an upshift; gain 0.3 for 1 s from the step 3 engages */
  const double t1[] = {1, 1.5}, d1[] = {-2, 3};
  ts_sim *s = run_traced(timer(4, "upshift_fuel", "", "gear", 2, 2, t1, d1, NULL), sig, ix);
  if (s) {
    CHECK(ts_at(s, ix[0], 0) == 0); /* the first gear of the run is no upshift */
    CHECK(ts_at(s, ix[0], 1.2) == 0);
    CHECK(ts_at(s, ix[0], 1.5) == 0); /* logged before the update that sees gear 3 */
    CHECK(ts_at(s, ix[0], 1.51) == 0.3);
    CHECK(ts_at(s, ix[0], 2.5) == 0.3); /* logged before the update that ends it */
    CHECK(ts_at(s, ix[0], 2.51) == 0);
    CHECK_NEAR(ts_last(s, ix[1]), 0.3 * 1, 1e-12);
  }
  ts_free(s);
  /* 3 -> 0 -> 2: a downshift, nothing */
  const double t2[] = {1, 1.5}, d2[] = {-3, 2};
  s = run_traced(timer(4, "upshift_fuel", "", "gear", 3, 2, t2, d2, NULL), sig, ix);
  if (s) {
    CHECK(max_abs(s, ix[0]) == 0);
    CHECK(ts_last(s, ix[1]) == 0);
  }
  ts_free(s);
  /* 1 -> 2 directly and 2 -> 3 while the first penalty runs (restart), then 3 -> 2 -> 3
   * (an upshift again, from the downshifted gear): gain 1, duration 0.5 s: penalties over
   * [1, 1.2) + [1.2, 1.7) + [3, 3.5) */
  const double t3[] = {1, 1.2, 2, 3}, d3[] = {1, 1, -1, 1};
  s = run_traced(timer(5, "upshift_fuel", "<param name='gain' value='1'/><param name='duration' "
                       "value='0.5'/>", "gear", 1, 4, t3, d3, NULL), sig, ix);
  if (s) {
    CHECK(ts_at(s, ix[0], 1.6) == 1);
    CHECK(ts_at(s, ix[0], 1.71) == 0);
    CHECK(ts_at(s, ix[0], 2.5) == 0);
    CHECK_NEAR(ts_last(s, ix[1]), 0.2 + 0.5 + 0.5, 1e-12);
  }
  ts_free(s);
  /* a duration between steps rounds up to whole steps: 0.333 s lasts 34 steps */
  const double t4[] = {1}, d4[] = {1};
  s = run_traced(timer(3, "upshift_fuel", "<param name='duration' value='0.333'/>", "gear", 2, 1,
                       t4, d4, NULL), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 0.3 * 0.34, 1e-12);
  ts_free(s);
}

static void neutral_idle(void) {
  int ix[2];
  const char *sig[] = {"x.open", "y", NULL};
  char more[4096], b[2048];
  /* v: 5 m/s, 0 from t = 2; brake pressed over [1.5, 6): the stop condition holds over
   * [2, 6); with delay 1 s it decouples at t = 3 and recouples at t = 6 */
  const double vt[] = {2}, vd[] = {-5};
  snprintf(more, sizeof more, "%s<wire from='v' to='x.v'/>", pw(b, sizeof b, "v", 5, 1, vt, vd));
  const double bt[] = {1.5, 6}, bd[] = {1, -1};
  ts_sim *s = run_traced(timer(8, "neutral_idle", "", "brake", 0, 2, bt, bd, more), sig, ix);
  if (s) {
    CHECK(ts_at(s, ix[0], 2.99) == 0);
    CHECK(ts_at(s, ix[0], 3) == 0); /* logged before the update that decides */
    CHECK(ts_at(s, ix[0], 3.01) == 0.8);
    CHECK(ts_at(s, ix[0], 6) == 0.8);
    CHECK(ts_at(s, ix[0], 6.01) == 0);
    /* decided at a major step, applied over that step: open 0.8 over [3, 6) */
    CHECK_NEAR(ts_last(s, ix[1]), 0.8 * 3, 1e-12);
  }
  ts_free(s);
  /* the car moving off ends it at once even with the brake held: v back to 3 m/s at t = 5 */
  const double vt2[] = {2, 5}, vd2[] = {-5, 3};
  snprintf(more, sizeof more, "%s<wire from='v' to='x.v'/>", pw(b, sizeof b, "v", 5, 2, vt2, vd2));
  s = run_traced(timer(8, "neutral_idle", "<param name='fraction' value='1'/>", "brake", 0, 2, bt,
                       bd, more), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 1 * (5 - 3), 1e-12);
  ts_free(s);
  /* delay 0: decoupled from the first step of the condition; delay 2.5 s: from 4.5 */
  snprintf(more, sizeof more, "%s<wire from='v' to='x.v'/>", pw(b, sizeof b, "v", 5, 1, vt, vd));
  s = run_traced(timer(8, "neutral_idle", "<param name='delay' value='0'/>", "brake", 0, 2, bt, bd,
                       more), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 0.8 * 4, 1e-12);
  ts_free(s);
  s = run_traced(timer(8, "neutral_idle", "<param name='delay' value='2.5'/>", "brake", 0, 2, bt,
                       bd, more), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 0.8 * 1.5, 1e-12);
  ts_free(s);
  /* brake taps shorter than the delay restart it: pressed [2, 2.8), [3, 3.9), [4, 6) with the
   * car stopped from 2: decoupled from 5 to 6 only */
  const double bt3[] = {2, 2.8, 3, 3.9, 4, 6}, bd3[] = {1, -1, 1, -1, 1, -1};
  s = run_traced(timer(8, "neutral_idle", "", "brake", 0, 6, bt3, bd3, more), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 0.8 * 1, 1e-12);
  ts_free(s);
  /* v_max: a creeping car at 0.5 m/s counts as stopped with v_max 1 m/s, not with 0.1 */
  snprintf(more, sizeof more, "%s<wire from='v' to='x.v'/>",
           pw(b, sizeof b, "v", 5, 1, vt, (const double[]){-4.5}));
  s = run_traced(timer(8, "neutral_idle", "", "brake", 0, 2, bt, bd, more), sig, ix);
  if (s) CHECK(ts_last(s, ix[1]) == 0);
  ts_free(s);
  s = run_traced(timer(8, "neutral_idle", "<param name='v_max' value='1'/>", "brake", 0, 2, bt, bd,
                       more), sig, ix);
  if (s) CHECK_NEAR(ts_last(s, ix[1]), 0.8 * 3, 1e-12);
  ts_free(s);
  CHECK_HAS(ts_error(one("neutral_idle", "<param name='fraction' value='1.2'/>")),
            "parameter 'fraction': 1.2 is outside its range 0..1");
}

/* Wired to an engine as diagnose wires them (running, E_brake, T_brake, dfco from the engine,
 * the accessory torque into its T_acc): the diagram sorts without an algebraic loop, and the
 * engine carries the load. */
static void wired(void) {
  const char *top = getenv("top_srcdir");
  char b[16384];
  snprintf(b, sizeof b,
           "<diagram format='1'><solver stop='3'/>"
           "<block name='eng' type='engine'><param name='map' value='%s/data/engines/"
           "2018_Toyota_2.5L_A25A-FKS_map.csv'/><param name='J' value='0.2'/></block>"
           "<block name='pedal' type='constant'><param name='value' value='0.3'/></block>"
           "<block name='shaft' type='rotating_load'><param name='J' value='0.3'/>"
           "<param name='w0' value='2000[rpm]'/></block>"
           "<block name='drag' type='gain'><param name='k' value='0.15'/></block>"
           "<block name='acc' type='accessory_load'><param name='P' value='1500'/></block>"
           "<block name='cold' type='cold_start'><param name='basis' value='energy'/></block>"
           "<block name='tr' type='transient_fuel'/><block name='dr' type='dfco_refuel'/>"
           "<wire from='pedal' to='eng.pedal'/><wire from='eng.T' to='shaft.T'/>"
           "<wire from='eng.J' to='shaft.J'/><wire from='shaft.w' to='eng.w drag acc.w tr.w'/>"
           "<wire from='drag' to='shaft.T_load'/><wire from='acc.T' to='eng.T_acc'/>"
           "<wire from='eng.running' to='acc.running cold.running'/>"
           "<wire from='eng.E_brake' to='cold.E'/><wire from='eng.T_brake' to='tr.T'/>"
           "<wire from='eng.dfco' to='dr.dfco'/></diagram>",
           top && *top ? top : ".");
  int ix[7];
  const char *sig[] = {"eng.T", "eng.T_brake", "shaft.w", "acc.T", "cold.fuel_adj",
                       "eng.E_brake", NULL};
  ts_sim *s = run_traced(b, sig, ix);
  if (!s) return;
  const double w = ts_last(s, ix[2]);
  CHECK(w > 100);
  CHECK_NEAR(ts_last(s, ix[3]), 1500 / w, 1e-9);
  CHECK_NEAR(ts_last(s, ix[0]), ts_last(s, ix[1]) - 1500 / w, 1e-9);
  /* the energy basis from the engine's own brake work since the first step */
  const double dE = ts_last(s, ix[5]) - s->v[ix[5]][0];
  CHECK(dE > 1e4);
  CHECK_NEAR(ts_last(s, ix[4]), c0_of(43200, 7200) * 0.3 * exp(-dE / 5e6), 1e-12);
  ts_free(s);
}

/* Repeated runs of a model give bit-identical traces (all run state in x and xd). */
static void repeatable(void) {
  const double t1[] = {1, 4}, d1[] = {1, -1};
  CHECK(tb_runs_identical(timer(8, "dfco_refuel", "", "dfco", 0, 2, t1, d1, NULL), "y"));
  const double t2[] = {1, 1.5}, d2[] = {-2, 3};
  CHECK(tb_runs_identical(timer(4, "upshift_fuel", "", "gear", 2, 2, t2, d2, NULL), "y"));
  CHECK(tb_runs_identical(transient(3, "", 100, 50), "x.fuel_adj"));
  CHECK(tb_runs_identical(cold(5, "<param name='basis' value='energy'/>",
                               "<block name='E' type='ramp'><param name='slope' value='1e5'/>"
                               "</block><wire from='E' to='x.E'/>"),
                          "x.fuel_adj"));
}

int main(void) {
  constants();
  ranges();
  accessory_load();
  spin_loss();
  cold_start();
  transient_fuel();
  dfco_refuel();
  upshift_fuel();
  neutral_idle();
  wired();
  repeatable();
  return tl_done("test_effects");
}
