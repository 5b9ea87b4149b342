/* test_electrical.c: battery, alternator, starter and accessory blocks and the conventional
 * electrical subsystem against analytic values and energy balances, and their parameter errors. */
#include <stdarg.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "testlib.h"
#include "testblk.h"

#define RPM (M_PI / 30)

static char xml[16384];

/* printf into the shared xml buffer */
static const char *fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
static const char *fmt(const char *f, ...) {
  va_list ap;
  va_start(ap, f);
  vsnprintf(xml, sizeof xml, f, ap);
  va_end(ap);
  return xml;
}

/* Load and run x, tracing the signals (NULL-terminated); NULL (and a failed check) on error. */
static ts_sim *run_traced(const char *x, const char *const *sig, int *idx) {
  ts_sim *s = ts_load(x);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "load failed: %s\n", ts_last_error);
    return NULL;
  }
  for (int i = 0; sig[i]; i++) {
    idx[i] = ts_trace(s, sig[i], 0);
    CHECK(idx[i] >= 0);
    if (idx[i] < 0) fprintf(stderr, "no signal %s\n", sig[i]);
  }
  int rc = ts_run(s);
  CHECK(rc == 0);
  if (rc) {
    fprintf(stderr, "run failed: %s\n", s->err.msg);
    ts_free(s);
    return NULL;
  }
  return s;
}

/* ---- battery ------------------------------------------------------------------------------ */

/* one step at t = 0: battery fed by constants I (and P), params as XML */
static const char *bat_step0(const char *current, const char *power, const char *params) {
  return fmt("<diagram format='1'><solver stop='0'/>"
             "<block name='i' type='constant'><param name='value' value='%s'/></block>"
             "<block name='p' type='constant'><param name='value' value='%s'/></block>"
             "<block name='b' type='battery'>%s</block>"
             "<wire from='i' to='b.I'/><wire from='p' to='b.P'/></diagram>",
             current, power, params);
}

static void battery_voltage(void) {
  /* open circuit: the OCV table (default 12.20 V at SOC 0.5) */
  CHECK_NEAR(tb_value(bat_step0("0", "0", "<param name='SOC0' value='0.5'/>"), "b.V"), 12.20,
             1e-12);
  CHECK_NEAR(tb_value(bat_step0("0", "0", "<param name='SOC0' value='0.625'/>"), "b.V"),
             (12.20 + 12.41) / 2, 1e-12);
  /* loaded: R0(SOC 0.5, 25 degC) = 6.5 mOhm, the RC pair starts uncharged */
  CHECK_NEAR(tb_value(bat_step0("100", "0", "<param name='SOC0' value='0.5'/>"), "b.V"),
             12.20 - 0.0065 * 100, 1e-12);
  CHECK_NEAR(tb_value(bat_step0("100", "0", "<param name='SOC0' value='0.5'/>"), "b.R0"), 0.0065,
             1e-15);
  /* R0 between temperature breakpoints: at 0 degC, SOC 1: 10 + (5 - 10) * 18/43 mOhm */
  CHECK_NEAR(tb_value(bat_step0("0", "0", "<param name='T0' value='273.15'/>"), "b.R0"),
             0.010 + (0.005 - 0.010) * 18.0 / 43.0, 1e-15);
  /* charging raises the terminal voltage */
  CHECK_NEAR(tb_value(bat_step0("-20", "0", "<param name='SOC0' value='0.5'/>"), "b.V"),
             12.20 + 0.0065 * 20, 1e-12);
  /* a constant-power load: V = (12 + sqrt(144 - 4 * 0.01 * 1200)) / 2, I = P / V */
  const char *pp = "<param name='ocv' value='12'/><param name='R0' value='0.01'/>";
  const double v = (12 + sqrt(144 - 48)) / 2;
  CHECK_NEAR(tb_value(bat_step0("0", "1200", pp), "b.V"), v, 1e-12);
  CHECK_NEAR(tb_value(bat_step0("0", "1200", pp), "b.I_eff"), 1200 / v, 1e-10);
  /* with a current as well: V = 12 - 0.01 (I + P/V) */
  const double a = 12 - 0.01 * 50, v2 = (a + sqrt(a * a - 4 * 0.01 * 600)) / 2;
  CHECK_NEAR(tb_value(bat_step0("50", "600", pp), "b.V"), v2, 1e-12);
  CHECK_NEAR(tb_value(bat_step0("50", "600", pp), "b.I_eff"), 50 + 600 / v2, 1e-10);
  /* more power than the terminals can deliver (12^2 / (4 * 0.01) = 3600 W) */
  CHECK_HAS(tb_run_error(bat_step0("0", "4000", pp)), "exceeds what the terminals can deliver");
}

static void battery_soc(void) {
  /* 30 A for 600 s from a 60 Ah battery: SOC falls by 30 * 600 / 216000 */
  const char *sig[] = {"b.SOC", "b.E_stored", NULL};
  int k[2];
  ts_sim *s = run_traced(
      "<diagram format='1'><solver stop='600'/>"
      "<block name='i' type='constant'><param name='value' value='30'/></block>"
      "<block name='b' type='battery'><param name='SOC0' value='0.9'/>"
      "<param name='ocv' value='12'/><param name='capacity' value='60' unit='Ah'/></block>"
      "<wire from='i' to='b.I'/></diagram>",
      sig, k);
  if (!s) return;
  CHECK_NEAR(ts_last(s, k[0]), 0.9 - 30.0 * 600 / 216000, 1e-12);
  CHECK_NEAR(ts_at(s, k[0], 300), 0.9 - 30.0 * 300 / 216000, 1e-12);
  /* a constant OCV: the chemical energy is OCV times the charge (the RC part is small) */
  CHECK(fabs(ts_last(s, k[1]) + 12.0 * 30 * 600) < 1e-3 * 12.0 * 30 * 600);
  ts_free(s);
  /* charging counts up, and the OCV follows the table */
  double soc = tb_value("<diagram format='1'><solver stop='100'/>"
                        "<block name='i' type='constant'><param name='value' value='-20'/></block>"
                        "<block name='b' type='battery'><param name='SOC0' value='0.5'/></block>"
                        "<wire from='i' to='b.I'/></diagram>",
                        "b.SOC");
  CHECK_NEAR(soc, 0.5 + 20.0 * 100 / 216000, 1e-12);
}

static void battery_energy(void) {
  /* discharge, then charge, with the RC pair and the default SOC/temperature tables; the
   * terminal energy integrated outside (integral of V * I_eff) and inside (E_out) must equal the
   * stored-energy decrease minus the loss */
  const char *sig[] = {"b.E_out", "b.E_stored", "b.E_loss", "e_term", "b.SOC", "b.temp",
                       "b.V", NULL};
  int k[7];
  ts_sim *s = run_traced(
      "<diagram format='1'><solver stop='600'/>"
      "<block name='i' type='step'><param name='time' value='200'/>"
      "<param name='before' value='150'/><param name='after' value='-25'/></block>"
      "<block name='p' type='constant'><param name='value' value='300'/></block>"
      "<block name='b' type='battery'><param name='SOC0' value='0.95'/></block>"
      "<block name='pw' type='product'/><block name='e_term' type='integrator'/>"
      "<wire from='i' to='b.I'/><wire from='p' to='b.P'/>"
      "<wire from='b.V' to='pw.u1'/><wire from='b.I_eff' to='pw.u2'/>"
      "<wire from='pw' to='e_term'/></diagram>",
      sig, k);
  if (!s) return;
  double worst = 0, scale = fabs(ts_last(s, k[0])) + fabs(ts_last(s, k[1]));
  for (long n = 0; n < s->n; n++) {
    double bal = s->v[k[0]][n] - (-s->v[k[1]][n] - s->v[k[2]][n]);
    worst = tl_worst(worst, fabs(bal));
    worst = tl_worst(worst, fabs(s->v[k[3]][n] - s->v[k[0]][n]));
  }
  CHECK(scale > 1e5);
  CHECK(worst < 1e-9 * scale);
  CHECK(ts_last(s, k[2]) > 0);                      /* dissipates */
  CHECK(ts_at(s, k[4], 200) < 0.95);                /* discharged, then */
  CHECK(ts_last(s, k[4]) > ts_at(s, k[4], 200));    /* recharged */
  CHECK(ts_last(s, k[5]) > 298.15);                 /* warmed up */
  /* the polarisation settles: the voltage rises for a while after the current reverses */
  CHECK(ts_at(s, k[6], 400) > ts_at(s, k[6], 201));
  ts_free(s);
}

static void battery_thermal(void) {
  /* constant heat R0 I^2 = 0.01 * 100^2 = 100 W into C_th = 15000 J/K, G_th = 2 W/K, from
   * T0 = 20 degC in 25 degC ambient: T = T_amb + Q/G + (T0 - T_amb - Q/G) exp(-t G/C) */
  const char *sig[] = {"b.temp", "b.E_loss", NULL};
  int k[2];
  ts_sim *s = run_traced(
      "<diagram format='1'><solver stop='1000'/>"
      "<block name='i' type='constant'><param name='value' value='100'/></block>"
      "<block name='b' type='battery'><param name='R0' value='0.01'/><param name='R1' value='0'/>"
      "<param name='T0' value='20' unit='degC'/><param name='T_amb' value='25' unit='degC'/>"
      "</block><wire from='i' to='b.I'/></diagram>",
      sig, k);
  if (!s) return;
  const double Q = 100, G = 2, C = 15000, Ta = 298.15, T0 = 293.15;
  double worst = 0;
  for (long n = 0; n < s->n; n++) {
    double t = s->t[n], ref = Ta + Q / G + (T0 - Ta - Q / G) * exp(-t * G / C);
    worst = tl_worst(worst, fabs(s->v[k[0]][n] - ref));
  }
  CHECK(worst < 1e-9);
  CHECK_NEAR(ts_last(s, k[1]), Q * 1000, 1e-6);
  ts_free(s);
}

static void battery_limits(void) {
  /* discharge limit at SOC 1, 25 degC: 800 A; the terminal voltage follows the limited current */
  const char *hi = bat_step0("2000", "0", "");
  CHECK_NEAR(tb_value(hi, "b.I_limit"), 800, 1e-12);
  CHECK_NEAR(tb_value(hi, "b.I_eff"), 800, 1e-12);
  CHECK_NEAR(tb_value(bat_step0("2000", "0", ""), "b.V"), 12.63 - 0.005 * 800, 1e-12);
  /* at -18 degC: 600 A */
  CHECK_NEAR(tb_value(bat_step0("2000", "0", "<param name='T0' value='255.15'/>"), "b.I_eff"), 600,
             1e-12);
  /* charge acceptance: 30 A at SOC 0.5, 25 degC; 0 at SOC 1; 21 A at SOC 0.7 */
  CHECK_NEAR(tb_value(bat_step0("-100", "0", "<param name='SOC0' value='0.5'/>"), "b.I_eff"), -30,
             1e-12);
  CHECK_NEAR(tb_value(bat_step0("-100", "0", ""), "b.I_eff"), 0, 1e-12);
  CHECK_NEAR(tb_value(bat_step0("0", "0", "<param name='SOC0' value='0.7'/>"), "b.I_limit_chg"),
             21, 1e-12);
  /* the discharge limit vanishes at SOC 0 */
  CHECK_NEAR(tb_value(bat_step0("50", "0", "<param name='SOC0' value='0'/>"), "b.I_eff"), 0,
             1e-12);
  /* limits given as 1-D tables on SOC only */
  CHECK_NEAR(tb_value(bat_step0("500", "0",
                                "<param name='SOC0' value='0.75'/><param name='temp_bp' value='[]'/>"
                                "<param name='soc_bp' value='[0 1]'/><param name='R0' value='0.01'/>"
                                "<param name='I_dis_max' value='[0 400]'/>"
                                "<param name='I_chg_max' value='[40 0]'/>"),
                       "b.I_eff"),
             300, 1e-12);
  /* limits that let SOC leave [0, 1] stop the run */
  CHECK_HAS(tb_run_error("<diagram format='1'><solver stop='100'/>"
                         "<block name='i' type='constant'><param name='value' value='100'/></block>"
                         "<block name='b' type='battery'><param name='SOC0' value='0.01'/>"
                         "<param name='I_dis_max' value='1000'/></block>"
                         "<wire from='i' to='b.I'/></diagram>"),
            "left [0, 1]");
}

static void battery_errors(void) {
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='capacity' value='0'/>")),
            "parameter 'capacity': 0; must be > 0");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='SOC0' value='1.5'/>")),
            "parameter 'SOC0': 1.5; must be within [0, 1]");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='R0' value='[0.01 0.02]'/>")),
            "parameter 'R0': 2 values, but soc_bp (4) x temp_bp (3) need 12 (or 1 for a constant)");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='R0' value='-0.01'/>")),
            "parameter 'R0': -0.01; must be >= 0");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='temp_bp' value='[]'/>"
                                         "<param name='R0' value='[0.01 0.02 0.03 -0.04]'/>")),
            "parameter 'R0': element 4 is -0.04; values must be >= 0");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='C1' value='0'/>")),
            "parameter 'C1': 0; must be > 0 and finite when R1 > 0");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='ocv' value='[12 0 12 12 12]'/>")),
            "parameter 'ocv': element 2 is 0; values must be > 0");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='ocv_soc' value='[0 0.5 0.4 0.8 1]'/>")),
            "parameter 'ocv_soc':");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='soc_bp' value='[0.5]'/>")),
            "parameter 'soc_bp': 1 breakpoint");
  CHECK_HAS(ts_error(bat_step0("0", "0", "<param name='capacity' value='60' unit='V'/>")),
            "capacity");
}

/* ---- alternator --------------------------------------------------------------------------- */

static void alternator_torque(void) {
  /* no battery model: the alternator covers 390 W at the target voltage, on a 14.2 V bus */
  const char *sig[] = {"a.T", "a.I", "a.E_elec", "a.E_loss", "a.E_mech", NULL};
  int k[5];
  const double w = 2000 * RPM;
  ts_sim *s = run_traced(
      "<diagram format='1'><solver stop='10'/>"
      "<block name='w' type='constant'><param name='value' value='2000[rpm]'/></block>"
      "<block name='p' type='constant'><param name='value' value='390'/></block>"
      "<block name='v' type='constant'><param name='value' value='14.2'/></block>"
      "<block name='a' type='alternator'/>"
      "<wire from='w' to='a.w'/><wire from='p' to='a.P_load'/><wire from='v' to='a.V'/>"
      "</diagram>",
      sig, k);
  if (!s) return;
  CHECK_NEAR(ts_last(s, k[1]), 390 / 14.2, 1e-12);
  CHECK_NEAR(ts_last(s, k[0]), 390 / (0.65 * w), 1e-12);
  CHECK_NEAR(ts_last(s, k[0]) * w, 600, 1e-10);
  CHECK_NEAR(ts_last(s, k[2]), 3900, 1e-8);
  CHECK_NEAR(ts_last(s, k[3]), 3900 * (1 / 0.65 - 1), 1e-8);
  CHECK_NEAR(ts_last(s, k[4]), ts_last(s, k[2]) + ts_last(s, k[3]), 1e-9);
  ts_free(s);
  /* vintage future: 75 %; a given efficiency overrides the vintage */
  const char *f = "<diagram format='1'><solver stop='0'/>"
                  "<block name='w' type='constant'><param name='value' value='100'/></block>"
                  "<block name='p' type='constant'><param name='value' value='300'/></block>"
                  "<block name='v' type='constant'><param name='value' value='14.2'/></block>"
                  "<block name='a' type='alternator'><param name='vintage' value='future'/>"
                  "<param name='mode' value='basic'/>%s</block>"
                  "<wire from='w' to='a.w'/><wire from='p' to='a.P_load'/><wire from='v' to='a.V'/>"
                  "</diagram>";
  CHECK_NEAR(tb_value(fmt(f, ""), "a.T") * 100, 300 / 0.75, 1e-10);
  CHECK_NEAR(tb_value(fmt(f, "<param name='efficiency' value='0.5'/>"), "a.T") * 100, 600, 1e-10);
  /* capacity: at 550 rpm the table gives 40 A; nothing at 300 rpm, at 0 and backwards */
  const char *c = "<diagram format='1'><solver stop='0'/>"
                  "<block name='w' type='constant'><param name='value' value='%s'/></block>"
                  "<block name='p' type='constant'><param name='value' value='3000'/></block>"
                  "<block name='v' type='constant'><param name='value' value='14'/></block>"
                  "<block name='a' type='alternator'/>"
                  "<wire from='w' to='a.w'/><wire from='p' to='a.P_load'/><wire from='v' to='a.V'/>"
                  "</diagram>";
  CHECK_NEAR(tb_value(fmt(c, "550[rpm]"), "a.I"), 40, 1e-12);
  CHECK_NEAR(tb_value(fmt(c, "550[rpm]"), "a.T"), 14 * 40 / (0.65 * 550 * RPM), 1e-10);
  CHECK_NEAR(tb_value(fmt(c, "300[rpm]"), "a.I"), 0, 0);
  CHECK_NEAR(tb_value(fmt(c, "300[rpm]"), "a.T"), 0, 0);
  CHECK_NEAR(tb_value(fmt(c, "0"), "a.T"), 0, 0);
  CHECK_NEAR(tb_value(fmt(c, "-10"), "a.T"), 0, 0);
  CHECK_NEAR(tb_value(fmt(c, "5000[rpm]"), "a.I"), 150, 1e-12);
}

/* alternator + battery: a constant engine speed, a constant power load */
static const char *bus(const char *stop, const char *speed, const char *bat, const char *alt,
                       const char *extra) {
  return fmt("<diagram format='1'><solver stop='%s'/>"
             "<block name='w' type='constant'><param name='value' value='%s'/></block>"
             "<block name='p' type='constant'><param name='value' value='390'/></block>"
             "<block name='a' type='alternator'>%s</block>"
             "<block name='neg' type='gain'><param name='k' value='-1'/></block>"
             "<block name='b' type='battery'>%s</block>%s"
             "<wire from='w' to='a.w'/><wire from='p' to='a.P_load b.P'/>"
             "<wire from='b.V' to='a.V'/><wire from='b.V0' to='a.V0'/>"
             "<wire from='b.R0' to='a.R0'/><wire from='b.I_limit_chg' to='a.I_chg_max'/>"
             "<wire from='b.SOC' to='a.SOC'/>"
             "<wire from='a.I' to='neg'/><wire from='neg' to='b.I'/></diagram>",
             stop, speed, alt, bat, extra);
}

static void alternator_regulation(void) {
  /* enough charge acceptance: the bus sits at the 14.2 V target while the battery charges at
   * (14.2 - V0) / R0 and the alternator supplies that plus the load */
  const char *bat = "<param name='SOC0' value='0.5'/><param name='R0' value='0.02'/>"
                    "<param name='I_chg_max' value='200'/>";
  const char *sig[] = {"b.V", "b.I_eff", "a.I", "a.T", "b.V0", "a.E_mech", "a.E_elec",
                       "a.E_loss", NULL};
  int k[8];
  ts_sim *s = run_traced(bus("20", "3000[rpm]", bat, "", ""), sig, k);
  if (!s) return;
  double worst = 0;
  for (long n = 0; n < s->n; n++) worst = tl_worst(worst, fabs(s->v[k[0]][n] - 14.2));
  CHECK(worst < 1e-9);
  CHECK_NEAR(ts_at(s, k[1], 10), -(14.2 - ts_at(s, k[4], 10)) / 0.02, 1e-8);
  CHECK_NEAR(ts_at(s, k[2], 10), 390 / 14.2 - ts_at(s, k[1], 10), 1e-8);
  CHECK_NEAR(ts_at(s, k[3], 10) * 3000 * RPM, 14.2 * ts_at(s, k[2], 10) / 0.65, 1e-8);
  CHECK_NEAR(ts_last(s, k[5]), ts_last(s, k[6]) + ts_last(s, k[7]), 1e-9 * ts_last(s, k[5]));
  ts_free(s);
  /* the default charge acceptance binds: the battery takes I_limit_chg (21 A at SOC 0.7) */
  const char *sig2[] = {"b.I_eff", "b.I_limit_chg", "b.V", NULL};
  ts_sim *s2 = run_traced(bus("20", "3000[rpm]", "<param name='SOC0' value='0.7'/>", "", ""), sig2, k);
  if (s2) {
    CHECK_NEAR(ts_at(s2, k[0], 10), -ts_at(s2, k[1], 10), 1e-9);
    CHECK(ts_at(s2, k[2], 10) < 14.2);
    ts_free(s2);
  }
  /* a charged battery: no charging, the alternator carries exactly the load */
  const char *sig3[] = {"b.I_eff", "a.T", "b.SOC", NULL};
  ts_sim *s3 = run_traced(bus("20", "2000[rpm]", "", "", ""), sig3, k);
  if (s3) {
    CHECK_NEAR(ts_last(s3, k[0]), 0, 1e-9);
    CHECK_NEAR(ts_last(s3, k[1]) * 2000 * RPM, 600, 1e-8);
    CHECK_NEAR(ts_last(s3, k[2]), 1, 1e-12);
    ts_free(s3);
  }
  /* at a speed where the alternator can give only 40 A, the battery covers the rest */
  const char *sig4[] = {"a.I", "b.I_eff", NULL};
  ts_sim *s4 = run_traced(bus("20", "550[rpm]", "<param name='SOC0' value='0.5'/>",
                              "", ""), sig4, k);
  if (s4) {
    CHECK_NEAR(ts_last(s4, k[0]), 40, 1e-12);
    CHECK(ts_last(s4, k[1]) < 0); /* still charging: 40 A > the 390 W load */
    ts_free(s4);
  }
  const char *sig5[] = {"a.I", "b.I_eff", "b.V", NULL};
  ts_sim *s5 = run_traced(
      fmt("<diagram format='1'><solver stop='1'/>"
          "<block name='w' type='constant'><param name='value' value='500[rpm]'/></block>"
          "<block name='p' type='constant'><param name='value' value='800'/></block>"
          "<block name='a' type='alternator'/>"
          "<block name='neg' type='gain'><param name='k' value='-1'/></block>"
          "<block name='b' type='battery'><param name='SOC0' value='0.5'/></block>"
          "<wire from='w' to='a.w'/><wire from='p' to='a.P_load b.P'/>"
          "<wire from='b.V' to='a.V'/><wire from='b.V0' to='a.V0'/>"
          "<wire from='b.R0' to='a.R0'/><wire from='b.I_limit_chg' to='a.I_chg_max'/>"
          "<wire from='a.I' to='neg'/><wire from='neg' to='b.I'/></diagram>"),
      sig5, k);
  if (s5) {
    CHECK_NEAR(ts_last(s5, k[0]), 80.0 / 3, 1e-12); /* I_max(500 rpm) */
    CHECK_NEAR(ts_last(s5, k[1]), 800 / ts_last(s5, k[2]) - 80.0 / 3, 1e-9);
    CHECK(ts_last(s5, k[1]) > 0);
    ts_free(s5);
  }
}

static void alternator_regen(void) {
  /* regen mode: cruising at V_cruise (the battery supplies part of the load), boosted to V_regen
   * while the flag is on (5 to 10 s): more current, more torque */
  const char *extra = "<block name='r' type='step'><param name='time' value='5'/></block>"
                      "<block name='r0' type='step'><param name='time' value='10'/>"
                      "<param name='after' value='-1'/></block>"
                      "<block name='flag' type='sum'/>"
                      "<wire from='r' to='flag.u1'/><wire from='r0' to='flag.u2'/>"
                      "<wire from='flag' to='a.regen'/>";
  const char *sig[] = {"a.I", "a.T", "a.V_target", "b.I_eff", "b.V", NULL};
  int k[5];
  ts_sim *s = run_traced(bus("20", "2000[rpm]", "<param name='SOC0' value='0.95'/>",
                             "<param name='mode' value='regen'/>", extra),
                         sig, k);
  if (!s) return;
  CHECK_NEAR(ts_at(s, k[2], 4), 12.5, 0);
  CHECK_NEAR(ts_at(s, k[2], 7), 14.8, 0);
  CHECK_NEAR(ts_at(s, k[2], 15), 12.5, 0);
  CHECK(ts_at(s, k[3], 4) > 0);                       /* cruising: the battery helps */
  CHECK(ts_at(s, k[3], 7) < 0);                       /* regen: it charges */
  CHECK(ts_at(s, k[0], 7) > ts_at(s, k[0], 4) + 10);  /* more output during the flag */
  CHECK(ts_at(s, k[1], 7) > ts_at(s, k[1], 4));
  CHECK(ts_at(s, k[0], 15) < ts_at(s, k[0], 7));
  CHECK_NEAR(ts_at(s, k[4], 4), 12.5, 1e-9);          /* the bus at the cruise target */
  /* the mode changes at the major step where the flag is first seen */
  long n5 = 0;
  while (n5 < s->n && s->t[n5] < 5 - 1e-9) n5++;
  CHECK(s->v[k[2]][n5] == 12.5 && s->v[k[2]][n5 + 1] == 14.8);
  ts_free(s);
  /* below SOC_min the target is V_set until SOC_min + SOC_band */
  const char *sig2[] = {"a.V_target", "b.SOC", NULL};
  ts_sim *s2 = run_traced(bus("30", "3000[rpm]",
                              "<param name='SOC0' value='0.795'/><param name='capacity' value='0.5' "
                              "unit='Ah'/><param name='I_chg_max' value='20'/>",
                              "<param name='mode' value='regen'/>", ""),
                          sig2, k);
  if (s2) {
    CHECK_NEAR(ts_at(s2, k[0], 0.5), 14.2, 0);
    /* 20 A into 0.5 Ah: SOC rises 0.011 per second; back to cruise after 0.825 */
    int back = 0;
    for (long n = 1; n < s2->n; n++)
      if (s2->v[k[0]][n] == 12.5 && s2->v[k[0]][n - 1] == 14.2) {
        back = 1;
        CHECK(s2->v[k[1]][n - 1] >= 0.82 - 1e-12);
        CHECK(s2->v[k[1]][n - 2] < 0.82);
      }
    CHECK(back);
    ts_free(s2);
  }
}

static void alternator_errors(void) {
  const char *f = "<diagram format='1'><solver stop='0'/>"
                  "<block name='w' type='constant'><param name='value' value='100'/></block>"
                  "<block name='a' type='alternator'>%s</block>"
                  "<wire from='w' to='a.w a.P_load a.V %s'/></diagram>";
  CHECK_HAS(ts_error(fmt(f, "<param name='efficiency' value='1.5'/>", "")),
            "parameter 'efficiency': 1.5; must be within (0, 1]");
  CHECK_HAS(ts_error(fmt(f, "<param name='I_max' value='[10 0 80 130 150]'/>", "")),
            "parameter 'I_max': starts at 10 A; the capacity at the first speed must be 0");
  CHECK_HAS(ts_error(fmt(f, "<param name='I_max' value='[0 80]'/>", "")),
            "parameter 'I_max': 2 values, but w_bp has 5 breakpoints");
  CHECK_HAS(ts_error(fmt(f, "<param name='I_max' value='100'/>", "")),
            "parameter 'I_max': 1 value, but w_bp has 5 breakpoints");
  CHECK_HAS(ts_error(fmt(f, "<param name='mode' value='regen'/>", "")),
            "regen mode needs the SOC input");
  CHECK_HAS(ts_error(fmt(f, "<param name='vintage' value='future'/>", "")),
            "regen mode needs the SOC input");
  CHECK_HAS(ts_error(fmt(f, "", "a.V0")), "connect both V0 and R0");
  CHECK_HAS(ts_error(fmt(f, "<param name='V_set' value='0'/>", "")),
            "parameter 'V_set': 0; must be > 0");
  CHECK_HAS(ts_error(fmt(f, "<param name='SOC_min' value='2'/>", "")),
            "parameter 'SOC_min': 2; must be within [0, 1]");
  CHECK_HAS(ts_error(fmt(f, "<param name='mode' value='boost'/>", "")), "mode");
}

/* ---- starter ------------------------------------------------------------------------------ */

static void starter_cranking(void) {
  /* the starter spins a 0.2 kg*m^2 load with 1 N*m/(rad/s) of drag up to 200 rpm, crank on
   * from 0 to 3 s; T_max = 30 N*m/L * 2 L = 60 N*m */
  const char *sig[] = {"s.T", "load.w", "s.cranking", "s.E_elec", "s.E_mech", "s.E_loss",
                       "load.E", "load.KE", "s.I", "s.P_elec", NULL};
  int k[10];
  ts_sim *s = run_traced(
      "<diagram format='1'><solver stop='5'/>"
      "<block name='c' type='step'><param name='time' value='3'/>"
      "<param name='before' value='1'/><param name='after' value='0'/></block>"
      "<block name='v' type='constant'><param name='value' value='12'/></block>"
      "<block name='s' type='starter'><param name='displacement' value='2' unit='L'/></block>"
      "<block name='load' type='rotating_load'><param name='J' value='0.2'/></block>"
      "<block name='drag' type='gain'><param name='k' value='1'/></block>"
      "<wire from='c' to='s.crank'/><wire from='v' to='s.V'/>"
      "<wire from='s.T' to='load.T'/><wire from='load.w' to='s.w drag'/>"
      "<wire from='drag' to='load.T_load'/></diagram>",
      sig, k);
  if (!s) return;
  const double wc = 200 * RPM;
  double tmax = 0;
  int saturated = 0;
  for (long n = 0; n < s->n; n++) {
    tmax = tl_max(tmax, s->v[k[0]][n]);
    if (fabs(s->v[k[0]][n] - 60) < 1e-12) saturated = 1;
    CHECK(s->v[k[0]][n] >= 0);
  }
  CHECK(tmax <= 60 + 1e-12);
  CHECK(saturated);                                  /* it starts at the torque limit */
  CHECK(fabs(ts_at(s, k[1], 1.5) - wc) < 0.01 * wc); /* at cranking speed */
  CHECK_NEAR(ts_at(s, k[1], 2.9), wc, 1e-3);         /* the integral removes the error */
  CHECK_NEAR(ts_at(s, k[0], 2.9), wc * 1, 1e-2);     /* holding the drag torque */
  CHECK_NEAR(ts_at(s, k[2], 2.9), 1, 0);
  CHECK_NEAR(ts_at(s, k[2], 3.5), 0, 0);             /* stopped */
  CHECK_NEAR(ts_at(s, k[0], 3.5), 0, 0);
  CHECK(ts_last(s, k[1]) < 0.01 * wc);               /* the load spins down */
  /* power and current at cranking speed, above w_min: exactly the fixed efficiency */
  CHECK_NEAR(ts_at(s, k[9], 2.9), ts_at(s, k[0], 2.9) * ts_at(s, k[1], 2.9) / 0.5, 1e-9);
  CHECK_NEAR(ts_at(s, k[8], 2.9), ts_at(s, k[9], 2.9) / 12, 1e-9);
  /* at standstill the power is taken at w_min = 100 rpm */
  CHECK_NEAR(ts_at(s, k[9], 0), 0, 0); /* the command is latched at the first major step */
  CHECK_NEAR(ts_at(s, k[9], 0.01), 60 * 100 * RPM / 0.5, 1e-9); /* still slow, saturated */
  /* energy: electrical = mechanical + loss; mechanical = drag work + kinetic energy */
  double worst = 0;
  for (long n = 0; n < s->n; n++)
    worst = tl_worst(worst, fabs(s->v[k[3]][n] - s->v[k[4]][n] - s->v[k[5]][n]));
  CHECK(worst < 1e-9 * ts_last(s, k[3]));
  CHECK_NEAR(ts_at(s, k[4], 3), ts_at(s, k[6], 3) + ts_at(s, k[7], 3), 1e-6 * ts_at(s, k[4], 3));
  CHECK(ts_last(s, k[5]) > 0);
  ts_free(s);
  /* a given T_max overrides the scaling */
  CHECK_NEAR(tb_value("<diagram format='1'><solver stop='0.05'/>"
                      "<block name='c' type='constant'><param name='value' value='1'/></block>"
                      "<block name='z' type='constant'><param name='value' value='0'/></block>"
                      "<block name='v' type='constant'><param name='value' value='12'/></block>"
                      "<block name='s' type='starter'><param name='T_max' value='42'/></block>"
                      "<wire from='c' to='s.crank'/><wire from='z' to='s.w'/>"
                      "<wire from='v' to='s.V'/></diagram>",
                      "s.T"),
             42, 0);
}

static void starter_errors(void) {
  const char *f = "<diagram format='1'><solver stop='0'/>"
                  "<block name='c' type='constant'><param name='value' value='1'/></block>"
                  "<block name='s' type='starter'>%s</block>"
                  "<wire from='c' to='s.crank s.w s.V'/></diagram>";
  CHECK_HAS(ts_error(fmt(f, "<param name='efficiency' value='0'/>")),
            "parameter 'efficiency': 0; must be within (0, 1]");
  CHECK_HAS(ts_error(fmt(f, "<param name='Kp' value='0'/>")), "parameter 'Kp': 0; must be > 0");
  CHECK_HAS(ts_error(fmt(f, "<param name='displacement' value='0'/>")),
            "parameter 'displacement': 0; must be > 0 and finite (T_max is 0)");
  CHECK_HAS(ts_error(fmt(f, "<param name='T_max' value='-5'/>")),
            "parameter 'T_max': -5; must be >= 0");
  CHECK_HAS(ts_error(fmt(f, "<param name='w_crank' value='2' unit='m'/>")), "w_crank");
  CHECK_HAS(tb_run_error("<diagram format='1'><solver stop='0.1'/>"
                         "<block name='c' type='constant'><param name='value' value='1'/></block>"
                         "<block name='z' type='constant'><param name='value' value='0'/></block>"
                         "<block name='s' type='starter'/>"
                         "<wire from='c' to='s.crank'/><wire from='z' to='s.w s.V'/></diagram>"),
            "cranking with a bus voltage of 0 V");
}

/* ---- accessory ---------------------------------------------------------------------------- */

static const char *acc(const char *speed, const char *vs, const char *params) {
  return fmt("<diagram format='1'><solver stop='0'/>"
             "<block name='w' type='constant'><param name='value' value='%s'/></block>"
             "<block name='v' type='constant'><param name='value' value='%s'/></block>"
             "<block name='a' type='accessory'>%s</block>"
             "<wire from='w' to='a.w'/><wire from='v' to='a.v'/></diagram>",
             speed, vs, params);
}

static void accessory_lookup(void) {
  /* a fan on engine speed: 100 W at 1000 rpm to 300 W at 3000 rpm */
  const char *fan = "<param name='kind' value='fan'/><param name='bp_w' value='[1000 3000]' "
                    "unit='rpm'/><param name='elec_table' value='[100 300]'/>";
  CHECK_NEAR(tb_value(acc("2000[rpm]", "0", fan), "a.P_elec"), 200, 1e-10);
  CHECK_NEAR(tb_value(acc("5000[rpm]", "0", fan), "a.P_elec"), 300, 1e-10); /* held */
  CHECK_NEAR(tb_value(acc("2000[rpm]", "0", fan), "a.T_mech"), 0, 0);
  /* power steering on vehicle speed (mechanical): 400 W parked to 100 W at 30 m/s */
  const char *ps = "<param name='kind' value='power_steering'/><param name='bp_v' value='[0 30]'/>"
                   "<param name='mech_table' value='[400 100]'/>";
  CHECK_NEAR(tb_value(acc("1500[rpm]", "10", ps), "a.P_mech"), 300, 1e-10);
  CHECK_NEAR(tb_value(acc("1500[rpm]", "10", ps), "a.T_mech"), 300 / (1500 * RPM), 1e-12);
  /* A/C on both: rows along bp_w, columns along bp_v, plus a constant */
  const char *ac = "<param name='kind' value='ac'/><param name='bp_w' value='[1000 2000]' "
                   "unit='rpm'/><param name='bp_v' value='[0 20]'/>"
                   "<param name='mech_table' value='[1000 800; 2000 1600]'/>"
                   "<param name='P_mech' value='50'/><param name='P_elec' value='20'/>";
  CHECK_NEAR(tb_value(acc("1500[rpm]", "10", ac), "a.P_mech"), 50 + (1000 + 800 + 2000 + 1600) / 4.0,
             1e-10);
  CHECK_NEAR(tb_value(acc("1500[rpm]", "10", ac), "a.P_elec"), 20, 0);
  /* low speed: linear through 0 below w_min (300 rpm) */
  const char *m = "<param name='P_mech' value='600'/>";
  CHECK_NEAR(tb_value(acc("300[rpm]", "0", m), "a.T_mech"), 600 / (300 * RPM), 1e-12);
  CHECK_NEAR(tb_value(acc("150[rpm]", "0", m), "a.T_mech"), 0.5 * 600 / (300 * RPM), 1e-12);
  CHECK_NEAR(tb_value(acc("0", "0", m), "a.T_mech"), 0, 0);
  /* vintage: the paper's generic load */
  CHECK_NEAR(tb_value(acc("100", "0", "<param name='vintage' value='present'/>"), "a.P_elec"), 390,
             0);
  CHECK_NEAR(tb_value(acc("100", "0", "<param name='vintage' value='future'/>"), "a.P_elec"), 290,
             0);
  CHECK_NEAR(tb_value(acc("100", "0", "<param name='vintage' value='future'/>"
                                      "<param name='P_elec' value='250'/>"),
                      "a.P_elec"),
             250, 0);
  CHECK_NEAR(tb_value(acc("100", "0", ""), "a.P_elec"), 0, 0);
  /* energies over 10 s at constant loads */
  const char *sig[] = {"a.E_mech", "a.E_elec", NULL};
  int k[2];
  ts_sim *s = run_traced("<diagram format='1'><solver stop='10'/>"
                         "<block name='w' type='constant'><param name='value' value='2000[rpm]'/>"
                         "</block><block name='a' type='accessory'><param name='P_mech' "
                         "value='500'/><param name='P_elec' value='200'/></block>"
                         "<wire from='w' to='a.w'/></diagram>",
                         sig, k);
  if (s) {
    CHECK_NEAR(ts_last(s, k[0]), 5000, 1e-8);
    CHECK_NEAR(ts_last(s, k[1]), 2000, 1e-8);
    ts_free(s);
  }
}

static void accessory_series(void) {
  /* a recorded load from a CSV through a timeseries block: 0 W at 0 s, 300 W at 2 s, 100 W at
   * 4 s (linear); E_elec is the exact integral of the piecewise-linear series */
  char dir[] = "/tmp/test_electrical_XXXXXX";
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    CHECK(0);
    return;
  }
  char path[256];
  snprintf(path, sizeof path, "%s/load.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    perror(path);
    CHECK(0);
    return;
  }
  fputs("time[s],P_elec[W],P_mech[kW]\n0,0,1\n2,300,1\n4,100,2\n", f);
  fclose(f);
  const char *sig[] = {"a.P_elec", "a.E_elec", "a.E_mech", "a.T_mech", NULL};
  int k[4];
  ts_sim *s = ts_load_in(dir, fmt("<diagram format='1'><solver stop='4'/>"
                                  "<block name='rec' type='timeseries'><param name='file' "
                                  "value='load.csv'/></block>"
                                  "<block name='w' type='constant'><param name='value' "
                                  "value='100'/></block>"
                                  "<block name='a' type='accessory'><param name='kind' "
                                  "value='ac'/></block>"
                                  "<wire from='w' to='a.w'/><wire from='rec.P_elec' "
                                  "to='a.P_elec_in'/><wire from='rec.P_mech' to='a.P_mech_in'/>"
                                  "</diagram>"),
                         NULL);
  CHECK(s != NULL);
  if (s) {
    for (int i = 0; sig[i]; i++) k[i] = ts_trace(s, sig[i], 0);
    CHECK(ts_run(s) == 0);
    CHECK_NEAR(ts_at(s, k[0], 1), 150, 1e-9);
    CHECK_NEAR(ts_at(s, k[0], 3), 200, 1e-9);
    CHECK_NEAR(ts_last(s, k[1]), 0.5 * 2 * 300 + 0.5 * 2 * (300 + 100), 1e-8);
    CHECK_NEAR(ts_at(s, k[3], 3), 1500.0 / 100, 1e-9);
    CHECK_NEAR(ts_last(s, k[2]), 2000 + 3000, 1e-8);
    ts_free(s);
  }
  unlink(path);
  rmdir(dir);
}

static void accessory_errors(void) {
  CHECK_HAS(ts_error(acc("100", "0", "<param name='bp_w' value='[0 100]'/>")),
            "parameter 'bp_w': breakpoints but no elec_table or mech_table");
  CHECK_HAS(ts_error(acc("100", "0", "<param name='elec_table' value='[1 2]'/>")),
            "parameter 'elec_table': 2 values but no breakpoints");
  CHECK_HAS(ts_error(acc("100", "0", "<param name='bp_w' value='[0 100 200]'/>"
                                     "<param name='mech_table' value='[1 2]'/>")),
            "parameter 'mech_table': 2 values, but bp_w has 3 breakpoints");
  CHECK_HAS(ts_error(acc("100", "0", "<param name='bp_w' value='[0 100]'/>"
                                     "<param name='bp_v' value='[0 10 20]'/>"
                                     "<param name='mech_table' value='[1 2 3 4 5]'/>")),
            "parameter 'mech_table': 5 values, but bp_w (2) x bp_v (3) need 6");
  CHECK_HAS(ts_error(acc("100", "0", "<param name='bp_w' value='[100 0]'/>"
                                     "<param name='mech_table' value='[1 2]'/>")),
            "parameter 'bp_w':");
  CHECK_HAS(ts_error(acc("100", "0", "<param name='kind' value='fan'/>"
                                     "<param name='vintage' value='present'/>")),
            "parameter 'vintage': the vintage load is the paper's total constant electrical load; "
            "it applies to kind generic only");
  CHECK_HAS(ts_error(acc("100", "0", "<param name='w_min' value='0'/>")),
            "parameter 'w_min': 0; must be > 0");
  CHECK_HAS(ts_error("<diagram format='1'><solver stop='0'/>"
                     "<block name='w' type='constant'><param name='value' value='1'/></block>"
                     "<block name='a' type='accessory'><param name='bp_v' value='[0 1]'/>"
                     "<param name='elec_table' value='[1 2]'/></block>"
                     "<wire from='w' to='a.w'/></diagram>"),
            "input v is not connected");
}

/* ---- the subsystem ------------------------------------------------------------------------ */

/* A wrapper of diagrams/subsystems/electrical_conventional.xml: engine speed from a constant,
 * regen and crank from constants (body may add blocks and override). */
static const char *sub_wrapper(const char *stop, const char *speed, const char *sub_params,
                               const char *regen, const char *extra) {
  const char *top = getenv("top_srcdir");
  return fmt("<diagram name='w' format='1'><solver stop='%s'/>"
             "<block name='w' type='constant'><param name='value' value='%s'/></block>"
             "<block name='crank' type='constant'><param name='value' value='0'/></block>"
             "%s"
             "<subsystem name='el' src='%s/diagrams/subsystems/electrical_conventional.xml'>%s"
             "</subsystem>"
             "<block name='pw' type='product'/>"
             "<wire from='w' to='el.w pw.u1'/><wire from='crank' to='el.crank'/>"
             "<wire from='regen' to='el.regen'/><wire from='el.T_acc' to='pw.u2'/>%s"
             "<log signal='pw' as='P_acc' unit='W'/>"
             "</diagram>",
             stop, speed, regen, top && *top ? top : ".", sub_params, extra);
}

#define REGEN_CONST "<block name='regen' type='constant'><param name='value' value='0'/></block>"

static void subsystem_check(void) {
  /* alphasim check: schema, load and compile of the wrapper and the subsystem file */
  const char *alphasim = getenv("ALPHASIM");
  if (!alphasim || !*alphasim) {
    fprintf(stderr, "ALPHASIM not set: skipping alphasim check\n");
    return;
  }
  char dir[] = "/tmp/test_electrical_XXXXXX", path[256], cmd[1024];
  if (!mkdtemp(dir)) {
    CHECK(0);
    return;
  }
  snprintf(path, sizeof path, "%s/wrapper.xml", dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    CHECK(0);
    return;
  }
  fputs(sub_wrapper("1", "2000[rpm]", "", REGEN_CONST, ""), f);
  fclose(f);
  snprintf(cmd, sizeof cmd, "'%s' check '%s' >/dev/null", alphasim, path);
  int rc = system(cmd);
  CHECK(rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
  unlink(path);
  rmdir(dir);
}

static void subsystem_present(void) {
  /* present vintage, charged battery: the mechanical load is 390 W / 0.65 = 600 W at any
   * speed where the alternator can carry the load */
  const char *speeds[] = {"1000[rpm]", "2000[rpm]", "4500[rpm]"};
  for (int i = 0; i < 3; i++) {
    const char *sig[] = {"pw", "el/battery.SOC", "el/battery.V", NULL};
    int k[3];
    ts_sim *s = run_traced(sub_wrapper("60", speeds[i], "", REGEN_CONST, ""), sig, k);
    if (!s) continue;
    double worst = 0;
    for (long n = 0; n < s->n; n++) worst = tl_worst(worst, fabs(s->v[k[0]][n] - 600));
    CHECK(worst < 1e-9);
    CHECK_NEAR(ts_last(s, k[1]), 1, 1e-12);
    CHECK_NEAR(ts_last(s, k[2]), 12.63, 1e-9);
    ts_free(s);
  }
  /* vintage future (regen mode, flag off): cruising, the battery helps, less than 290 / 0.75 */
  const char *sig[] = {"pw", NULL};
  int k[1];
  ts_sim *s = run_traced(sub_wrapper("10", "2000[rpm]", "<param name='vintage' value='future'/>",
                                     REGEN_CONST, ""),
                         sig, k);
  if (s) {
    CHECK(ts_last(s, k[0]) > 0 && ts_last(s, k[0]) < 290 / 0.75);
    ts_free(s);
  }
}

static void subsystem_regen_and_audit(void) {
  /* future vintage on a crank train: crank for 1.5 s, then the "engine" (a constant torque)
   * takes the load to about 2000 rpm; regen events from 20 to 30 s. The work taken by T_acc
   * equals the sum of the subsystem's energy outputs. */
  const char *extra =
      "<block name='fire' type='step'><param name='time' value='1.5'/>"
      "<param name='after' value='40'/></block>"
      "<block name='drive' type='sum'><param name='signs' value='+-'/></block>"
      "<block name='eng' type='rotating_load'><param name='J' value='0.2'/></block>"
      "<block name='drag' type='gain'><param name='k' value='0.18'/></block>"
      "<block name='cr' type='step'><param name='time' value='1.5'/>"
      "<param name='before' value='1'/><param name='after' value='0'/></block>"
      "<block name='r1' type='step'><param name='time' value='20'/></block>"
      "<block name='r2' type='step'><param name='time' value='30'/><param name='after' value='-1'/>"
      "</block><block name='regen' type='sum'/>"
      "<block name='p2' type='product'/><block name='work' type='integrator'/>"
      "<block name='audit' type='sum'><param name='signs' value='++++++'/></block>"
      "<wire from='r1' to='regen.u1'/><wire from='r2' to='regen.u2'/><wire from='regen' to='el.regen'/>"
      "<wire from='fire' to='drive.u1'/><wire from='el.T_acc' to='drive.u2 p2.u2'/>"
      "<wire from='drive' to='eng.T'/><wire from='eng.w' to='el.w p2.u1 drag'/>"
      "<wire from='drag' to='eng.T_load'/><wire from='cr' to='el.crank'/>"
      "<wire from='p2' to='work'/>"
      "<wire from='el.E_alternator' to='audit.u1'/><wire from='el.E_battery_loss' to='audit.u2'/>"
      "<wire from='el.E_battery_stored' to='audit.u3'/><wire from='el.E_acc_elec' to='audit.u4'/>"
      "<wire from='el.E_acc_mech' to='audit.u5'/><wire from='el.E_starter' to='audit.u6'/>";
  const char *top = getenv("top_srcdir");
  const char *x =
      fmt("<diagram name='w' format='1'><solver stop='40'/>%s"
          "<subsystem name='el' src='%s/diagrams/subsystems/electrical_conventional.xml'>"
          "<param name='vintage' value='future'/></subsystem></diagram>",
          extra, top && *top ? top : ".");
  const char *sig[] = {"work", "audit", "el/torque", "eng.w", "el/starter.cranking", "el/battery.SOC",
                       "el/starter.E_loss", "el/alternator.I", NULL};
  int k[8];
  ts_sim *s = run_traced(x, sig, k);
  if (!s) return;
  double worst = 0;
  for (long n = 0; n < s->n; n++) worst = tl_worst(worst, fabs(s->v[k[0]][n] - s->v[k[1]][n]));
  CHECK(ts_last(s, k[0]) > 3e3);
  CHECK(worst < 1e-9 * ts_last(s, k[0]));
  if (getenv("VERBOSE"))
    fprintf(stderr, "audit: work %.6f J, worst %.3g J\n", ts_last(s, k[0]), worst);
  CHECK_NEAR(ts_at(s, k[4], 1.0), 1, 0);                   /* cranking */
  CHECK(ts_at(s, k[2], 1.0) < 0);                          /* the starter drives */
  CHECK(fabs(ts_at(s, k[3], 1.4) - 200 * RPM) < 2 * RPM);  /* at cranking speed */
  CHECK_NEAR(ts_at(s, k[4], 2.0), 0, 0);
  CHECK(ts_last(s, k[6]) > 0);
  CHECK(ts_at(s, k[5], 1.5) < 1);                          /* cranking discharged it */
  CHECK(ts_at(s, k[3], 19) > 1800 * RPM);
  CHECK(ts_at(s, k[7], 25) > ts_at(s, k[7], 19) + 10);     /* regen raises the output */
  CHECK(ts_at(s, k[2], 25) > ts_at(s, k[2], 19));
  CHECK(ts_at(s, k[7], 35) < ts_at(s, k[7], 25));
  ts_free(s);
  CHECK(tb_runs_identical(x, "el/torque"));
}

int main(void) {
  battery_voltage();
  battery_soc();
  battery_energy();
  battery_thermal();
  battery_limits();
  battery_errors();
  alternator_torque();
  alternator_regulation();
  alternator_regen();
  alternator_errors();
  starter_cranking();
  starter_errors();
  accessory_lookup();
  accessory_series();
  accessory_errors();
  subsystem_check();
  subsystem_present();
  subsystem_regen_and_audit();
  return tl_done("test_electrical");
}
