/* test_controllers.c: driver (cycle following, standstill hold, full throttle), alphashift on a
 * synthetic engine map (steady-speed gears, vintage rules, forced and demand shifts, no
 * hunting), shift_table, lockup_control by vintage, parameter errors. */
#include <dirent.h>
#include <sys/stat.h>

#include "testlib.h"
#include "testsim.h"

#define MPH 0.44704
#define RPM (M_PI / 30)

static char dir[] = "/tmp/tctlXXXXXX";

static ts_sim *load_ok(const char *xml) { return ts_load_ok_in(dir, xml); }

static const char *err_in_dir(const char *xml) {
  ts_sim *s = ts_load_in(dir, xml, NULL);
  if (s) {
    ts_free(s);
    return "";
  }
  return ts_last_error;
}

/* remove the test directory and the files written into it */
static void remove_dir(void) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  char path[512];
  while ((e = readdir(d)))
    if (e->d_name[0] != '.') {
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
      unlink(path);
    }
  closedir(d);
  rmdir(dir);
}

static void write_file(const char *name, const char *text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

/* ---- driver ------------------------------------------------------------------------------ */

/* The cycle (m/s): stand 5 s, ramp to 15 m/s at 1.5 m/s^2 (5-15 s), cruise, step down to 10
 * m/s at 25 s, cruise, ramp to 0 at 1.25 m/s^2 (35-43 s), stand to 55 s, launch again. */
static const char *cycle_csv =
    "time_s,speed_mps\n0,0\n5,0\n15,15\n25,15\n25.01,10\n35,10\n43,0\n55,0\n60,5\n";

/* A first-order "vehicle": v' = 2.5 accel - 4 brake - 0.05 v - 0.05 + creep, v >= 0 (creep:
 * a torque converter's idle push the brakes must hold at standstill). */
static const char *driver_xml =
    "<diagram format='1'><solver step='0.01' stop='60'/>"
    "<block name='cyc' type='timeseries'><param name='file' value='cycle.csv'/></block>"
    "<block name='ahead' type='timeseries'><param name='file' value='cycle.csv'/>"
    "<param name='offset' value='-0.25'/></block>"
    "<block name='drv' type='driver'>%s</block>"
    "<block name='ka' type='gain'><param name='k' value='2.5'/></block>"
    "<block name='kb' type='gain'><param name='k' value='-4'/></block>"
    "<block name='kd' type='gain'><param name='k' value='-0.05'/></block>"
    "<block name='c' type='constant'><param name='value' value='0.25'/></block>"
    "<block name='acc' type='sum'><param name='signs' value='++++'/></block>"
    "<block name='v' type='integrator'><param name='lower' value='0'/></block>"
    "<wire from='ahead.speed' to='drv.v_ahead'/><wire from='v' to='drv.v'/>"
    "<wire from='drv.accel' to='ka'/><wire from='drv.brake' to='kb'/><wire from='v' to='kd'/>"
    "<wire from='ka' to='acc.u1'/><wire from='kb' to='acc.u2'/><wire from='kd' to='acc.u3'/>"
    "<wire from='c' to='acc.u4'/><wire from='acc' to='v'/>%s</diagram>";

static void driver_follow(void) {
  char xml[4096];
  snprintf(xml, sizeof xml, driver_xml, "", "");
  ts_sim *s = load_ok(xml);
  if (!s) return;
  int v = ts_trace(s, "v", 0), tgt = ts_trace(s, "cyc.speed", 0), a = ts_trace(s, "drv.accel", 0),
      b = ts_trace(s, "drv.brake", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  double worst = 0, vmax_stand = 0, both = 0;
  for (long k = 0; k < s->n; k++) {
    double t = s->t[k];
    int settling = (t > 24.7 && t < 27); /* the step down: 5 m/s at once (0.25 s early) */
    if (!settling) worst = tl_worst(worst, fabs(s->v[v][k] - s->v[tgt][k]));
    if (t > 44 && t < 54.7) vmax_stand = tl_max(vmax_stand, s->v[v][k]); /* launch 0.25 s early */
    both = tl_max(both, tl_min(s->v[a][k], s->v[b][k]));
  }
  CHECK(worst < 2 * MPH);       /* within +-2 mph of the cycle outside the step */
  CHECK(vmax_stand == 0);       /* the brake holds against the creep */
  CHECK(both == 0);             /* never both pedals */
  CHECK(ts_at(s, b, 50) == 1 && ts_at(s, a, 50) == 0);
  /* after 12 s at a standstill target the integrator has not wound up: the launch (the
   * look-ahead target leaves 0 at 54.75 s) releases the brake at once and tracks the ramp,
   * about 0.25 s ahead of the cycle */
  CHECK(ts_at(s, b, 54.85) == 0 && ts_at(s, a, 54.85) > 0);
  CHECK(fabs(ts_at(s, v, 59) - 4.25) < 0.5 * MPH);
  CHECK(ts_at(s, v, 26.5) < 10 + 2 * MPH); /* the step is settled after 1.5 s */
  ts_free(s);
}

static void driver_full_throttle(void) {
  char xml[4096];
  snprintf(xml, sizeof xml, driver_xml, "<param name='full_throttle' value='true'/>", "");
  ts_sim *s = load_ok(xml);
  if (s) {
    int a = ts_trace(s, "drv.accel", 0), b = ts_trace(s, "drv.brake", 0), v = ts_trace(s, "v", 0);
    if (ts_run_ok(s)) {
      double amin = 1, bmax = 0;
      for (long k = 0; k < s->n; k++) amin = tl_min(amin, s->v[a][k]), bmax = tl_max(bmax, s->v[b][k]);
      CHECK(amin == 1 && bmax == 0);
      CHECK(ts_last(s, v) > 30); /* far beyond the cycle */
    }
    ts_free(s);
  }
  /* the full input: full throttle from 30 s to 33 s, then following again */
  snprintf(xml, sizeof xml, driver_xml, "",
           "<block name='wot' type='step'><param name='time' value='30'/></block>"
           "<block name='off' type='step'><param name='time' value='33'/></block>"
           "<block name='win' type='sum'><param name='signs' value='+-'/></block>"
           "<wire from='wot' to='win.u1'/><wire from='off' to='win.u2'/>"
           "<wire from='win' to='drv.full'/>");
  s = load_ok(xml);
  if (!s) return;
  int a = ts_trace(s, "drv.accel", 0), v = ts_trace(s, "v", 0), tgt = ts_trace(s, "cyc.speed", 0);
  if (ts_run_ok(s)) {
    CHECK(ts_at(s, a, 29.5) < 1);
    CHECK(ts_at(s, a, 31) == 1 && ts_at(s, a, 32.9) == 1);
    CHECK(ts_at(s, v, 33) > 16);
    CHECK(ts_at(s, a, 33.5) == 0); /* braking back to the cycle */
    CHECK(fabs(ts_at(s, v, 38) - ts_at(s, tgt, 38)) < 2 * MPH);
  }
  ts_free(s);
}

/* ---- a synthetic engine map ---------------------------------------------------------------- */

/* WOT torque (N*m) at speed rpm: 100 at 600, 150 at 1000, 200 from 2000 to 4500, 120 at 6000 */
static double wot(double rpm) {
  static const double sp[] = {600, 1000, 1500, 2000, 4500, 5000, 5500, 6000},
                      tq[] = {100, 150, 180, 200, 200, 173.333333333333, 146.666666666667, 120};
  for (int i = 0; i + 1 < 8; i++)
    if (rpm <= sp[i + 1]) return tq[i] + (tq[i + 1] - tq[i]) * (rpm - sp[i]) / (sp[i + 1] - sp[i]);
  return 120;
}

/* Willans-line fuel (g/s): indicated power over 38 % and 42.67 MJ/kg, friction torque
 * 15 + 2e-6 rpm^2 N*m, at least 0.05 g/s; with knock, a penalty of up to 25 % below 2000 rpm
 * above 60 % of WOT torque (the lower gear then wins: a consumption downshift). */
static void write_map(const char *name, int knock) {
  static const double sp[] = {600, 1000, 1500, 2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500, 6000};
  static const double tq[] = {-50, 0, 25, 50, 75, 100, 125, 150, 175, 200, 250};
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  fprintf(f, "# synthetic test map\nspeed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n");
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 11; j++) {
      double w = sp[i] * RPM, T = tq[j], Tf = 15 + 2e-6 * sp[i] * sp[i];
      double fuel = fmax(w * (T + Tf) / (0.38 * 42.67e3), 0.05);
      if (knock) {
        double load = fmax(0, T / wot(sp[i]) - 0.6) / 0.4, low = fmax(0, (2000 - sp[i]) / 1000);
        fuel *= 1 + 0.25 * fmin(load, 1) * fmin(low, 1);
      }
      fprintf(f, "%g,%g,%.9g,%.9g,%g\n", sp[i], T, fuel, wot(sp[i]), -20 - 0.005 * sp[i]);
    }
  fclose(f);
}

/* A 6-speed: ratios 4.0 2.5 1.6 1.2 1.0 0.8, final drive 3.5, radius 0.3 m, so the input speed
 * per m/s is [445.6 278.5 178.3 133.7 111.4 89.1] rpm. Minimum speeds in gear (present)
 * [800 880 960 1040 1120 1200] rpm, after an upshift max(min + 95.5, 1200) rpm; future
 * [800 850 900 950 1000 1050] and max(min + 95.5, 1050). Rated power 94.2 kW at 4500 rpm,
 * 98 % of it up to 4816.6 rpm: redline 4816.6 rpm (< 6000 - 650), after a downshift at most
 * 3853.3 rpm. */
static const char *shift_xml =
    "<diagram format='1'><solver step='0.01' stop='%g'/>"
    "<block name='v' type='%s'>%s</block>"
    "<block name='pedal' type='%s'>%s</block>"
    "<block name='sh' type='alphashift'><param name='map' value='%s'/>"
    "<param name='ratios' value='[4.0 2.5 1.6 1.2 1.0 0.8]'/><param name='final_drive' value='3.5'/>"
    "<param name='radius' value='0.3'/>%s</block>"
    "<wire from='v' to='sh.v'/><wire from='pedal' to='sh.accel'/>"
    "<wire from='sh.gear_cmd' to='sh.gear'/>%s</diagram>";

typedef struct shift_run {
  int ok;
  double first_gear_change_t; /* time of the first command change */
  int first_new;              /* the first new command */
  int final;
  int changes;
  int hunts;                  /* A -> B -> A within 1 s */
  int limit_violations;       /* steps with the input speed outside [min in gear, redline] by
                                 more than 1 % (present vintage; 1st may be slower, top faster) */
} shift_run;

/* present-vintage limits of the test gearbox (see shift_xml) */
static int outside_limits(int g, double v) {
  static const double rpm_per_mps[] = {4.0 * 3.5 / 0.3 / RPM, 2.5 * 3.5 / 0.3 / RPM,
                                       1.6 * 3.5 / 0.3 / RPM, 1.2 * 3.5 / 0.3 / RPM,
                                       1.0 * 3.5 / 0.3 / RPM, 0.8 * 3.5 / 0.3 / RPM};
  static const double w_min[] = {800, 880, 960, 1040, 1120, 1200};
  const double rpm = v * rpm_per_mps[g - 1];
  return (g > 1 && rpm < 0.99 * w_min[g - 1]) || (g < 6 && rpm > 1.01 * 4816.6);
}

static shift_run run_shift(double stop, const char *vtype, const char *vparams, const char *ptype,
                           const char *pparams, const char *map, const char *params,
                           const char *extra) {
  shift_run R = {0};
  char xml[8192];
  snprintf(xml, sizeof xml, shift_xml, stop, vtype, vparams, ptype, pparams, map, params, extra);
  ts_sim *s = load_ok(xml);
  if (!s) return R;
  int g = ts_trace(s, "sh", 0), v = ts_trace(s, "v", 0);
  if (ts_run_ok(s)) {
    for (long k = 1; k < s->n; k++)
      if (s->t[k] > 0.05 && outside_limits((int)s->v[g][k - 1], s->v[v][k])) R.limit_violations++;
    R.ok = 1;
    R.first_gear_change_t = -1;
    double prev_t[3] = {-1e9, -1e9, -1e9};
    int prev_g[3] = {(int)s->v[g][0], -1, -1};
    for (long k = 1; k < s->n; k++) {
      if (s->v[g][k] == s->v[g][k - 1]) continue;
      if (R.changes++ == 0) R.first_gear_change_t = s->t[k], R.first_new = (int)s->v[g][k];
      prev_g[2] = prev_g[1], prev_g[1] = prev_g[0], prev_g[0] = (int)s->v[g][k];
      prev_t[2] = prev_t[1], prev_t[1] = prev_t[0], prev_t[0] = s->t[k];
      if (prev_g[0] == prev_g[2] && prev_t[0] - prev_t[1] < 1) R.hunts++;
    }
    R.final = (int)ts_last(s, g);
  }
  ts_free(s);
  return R;
}

#define CONST(x) "<param name='value' value='" x "'/>"

static void alphashift_steady(void) {
  /* 10 m/s, pedal 0.2, from 1st: in 1st 4456 rpm, demand 0.2 x 200 x 466.6 rad/s = 18.7 kW;
   * 2nd-4th are feasible (4th 1337 rpm, 133 N*m <= 0.9 x 170), 5th (1114) and 6th (891) are
   * below the minimum after an upshift; least fuel (Willans: lowest speed) is 4th, a skip
   * shift at the first step. In 4th the demand is 0.2 x WOT power there: stays. */
  shift_run R = run_shift(5, "constant", CONST("10"), "constant", CONST("0.2"), "map.csv", "", "");
  CHECK(R.ok && R.final == 4 && R.first_new == 4 && R.changes == 1);
  CHECK(R.first_gear_change_t <= 0.011); /* decided at the first step, output the next */
  /* 25 m/s, pedal 0.3: 6th at 2228 rpm... from 1st (11140 rpm, above redline) one gear up at
   * a time while above redline (1 -> 2 at 6963 rpm -> 3 at 4456 rpm), then least fuel */
  R = run_shift(5, "constant", CONST("25"), "constant", CONST("0.3"), "map.csv", "", "");
  CHECK(R.ok && R.final == 6);
}

static void alphashift_vintage(void) {
  /* 13.5 m/s, pedal 0.05: 6th would run at 1203 rpm, below present's 1295 rpm minimum after an
   * upshift but above future's 1145 rpm */
  shift_run P = run_shift(5, "constant", CONST("13.5"), "constant", CONST("0.05"), "map.csv",
                          "<param name='gear0' value='2'/>", "");
  shift_run F = run_shift(5, "constant", CONST("13.5"), "constant", CONST("0.05"), "map.csv",
                          "<param name='gear0' value='2'/><param name='vintage' value='future'/>", "");
  CHECK(P.ok && P.final == 5);
  CHECK(F.ok && F.final == 6);
  /* minimum speed in gear: at 8.5 m/s 4th turns 1136 rpm, above present's 1040 rpm minimum
   * but below the 1215.5 rpm needed after an upshift into it: from 3rd present stays in 3rd,
   * future (1045.5 rpm after an upshift into 4th) goes to 4th */
  P = run_shift(5, "constant", CONST("8.5"), "constant", CONST("0.1"), "map.csv",
                "<param name='gear0' value='3'/>", "");
  F = run_shift(5, "constant", CONST("8.5"), "constant", CONST("0.1"), "map.csv",
                "<param name='gear0' value='3'/><param name='vintage' value='future'/>", "");
  CHECK(P.ok && P.final == 3);
  CHECK(F.ok && F.final == 4);
  /* consumption-based downshift (future only): 6th at 15 m/s (1337 rpm) and pedal 0.85
   * (85 % of WOT torque) sits in the knock-penalised region, +10 % fuel; 5th (1671 rpm, 62 %
   * of WOT) is about 5 % better. In 5th the demand grows (pedal x WOT power there) and 4th
   * saves only about 1 %: it stays in 5th */
  write_map("knock.csv", 1);
  P = run_shift(5, "constant", CONST("15"), "constant", CONST("0.85"), "knock.csv",
                "<param name='gear0' value='6'/>", "");
  F = run_shift(5, "constant", CONST("15"), "constant", CONST("0.85"), "knock.csv",
                "<param name='gear0' value='6'/><param name='vintage' value='future'/>", "");
  CHECK(P.ok && P.final == 6 && P.changes == 0);
  CHECK(F.ok && F.final == 5 && F.changes == 1);
  /* ... and it is a parameter */
  P = run_shift(5, "constant", CONST("15"), "constant", CONST("0.85"), "knock.csv",
                "<param name='gear0' value='6'/><param name='consumption_downshifts' value='on'/>", "");
  CHECK(P.ok && P.final == F.final);
}

static void alphashift_forced_demand(void) {
  /* below the minimum speed in 6th (8 m/s: 713 rpm): down to the highest gear within its
   * limits, 4th (1069 rpm >= 1040), in one command */
  shift_run R = run_shift(3, "constant", CONST("8"), "constant", CONST("0.1"), "map.csv",
                          "<param name='gear0' value='6'/>", "");
  CHECK(R.ok && R.first_new == 4 && R.final == 4);
  /* above redline in 1st (12 m/s: 5347 rpm): one up, to 2nd (3342 rpm); min_time long so no
   * consumption upshift follows */
  R = run_shift(3, "constant", CONST("12"), "constant", CONST("0.1"), "map.csv",
                "<param name='min_time' value='100'/>", "");
  CHECK(R.ok && R.first_new == 2 && R.final == 2);
  /* demand: 20 m/s in 5th (2228 rpm), pedal 0.95 > 1 - reserve: down at once despite
   * min_time; the demand (pedal x WOT power) grows in the lower gear, 4th cannot meet it either,
   * 3rd (3565 rpm) can; 2nd (5570 rpm) is above 80 % of redline and never chosen */
  R = run_shift(3, "constant", CONST("20"), "constant", CONST("0.95"), "map.csv",
                "<param name='gear0' value='5'/><param name='min_time' value='100'/>", "");
  CHECK(R.ok && R.first_new == 4 && R.final == 3);
  CHECK(R.first_gear_change_t <= 0.011);
  /* shifting blocks new commands */
  R = run_shift(3, "constant", CONST("20"), "constant", CONST("0.95"), "map.csv",
                "<param name='gear0' value='5'/>",
                "<block name='one' type='constant'><param name='value' value='1'/></block>"
                "<wire from='one' to='sh.shifting'/>");
  CHECK(R.ok && R.changes == 0 && R.final == 5);
}

static void alphashift_no_hunting(void) {
  /* speed 4 -> 30 -> 4 m/s over 120 s, pedal swinging 0..1 with a 17 s period: every kind of
   * shift happens, none is undone within 1 s (the rules have hysteresis between them) */
  shift_run R = run_shift(
      120, "sum", "<param name='signs' value='++'/>", "sum", "<param name='signs' value='++'/>",
      "map.csv", "",
      "<block name='clk' type='clock'/>"
      "<block name='w1' type='gain'><param name='k' value='pi/120'/></block>"
      "<block name='s1' type='math'><param name='function' value='sin'/></block>"
      "<block name='q1' type='math'><param name='function' value='square'/></block>"
      "<block name='k1' type='gain'><param name='k' value='26'/></block>"
      "<block name='c1' type='constant'><param name='value' value='4'/></block>"
      "<block name='w2' type='gain'><param name='k' value='2*pi/17'/></block>"
      "<block name='s2' type='math'><param name='function' value='sin'/></block>"
      "<block name='k2' type='gain'><param name='k' value='0.5'/></block>"
      "<block name='c2' type='constant'><param name='value' value='0.5'/></block>"
      "<wire from='clk' to='w1 w2'/><wire from='w1' to='s1'/><wire from='s1' to='q1'/>"
      "<wire from='q1' to='k1'/><wire from='k1' to='v.u1'/><wire from='c1' to='v.u2'/>"
      "<wire from='w2' to='s2'/><wire from='s2' to='k2'/><wire from='k2' to='pedal.u1'/>"
      "<wire from='c2' to='pedal.u2'/>");
  CHECK(R.ok && R.changes >= 10);
  CHECK(R.hunts == 0);
  CHECK(R.limit_violations == 0); /* minimum speed in gear and redline respected throughout */
}

/* dw moves every minimum-speed limit (the shift_speed effect), read from the dw input. */
static void alphashift_dw(void) {
  const char *dw = "<block name='dw' type='constant'><param name='value' value='%s'/></block>"
                   "<wire from='dw' to='sh.dw'/>";
  char extra[256];
  /* 10 m/s, pedal 0.2, from 3rd: without dw it upshifts to 4th (1337 rpm >= 1200 rpm after an
   * upshift); +200 rpm puts the minimum after an upshift into 4th at max(1040 + 200 + 95.5,
   * 1200 + 200) = 1400 rpm > 1337: it holds 3rd (1783 rpm) */
  shift_run R = run_shift(5, "constant", CONST("10"), "constant", CONST("0.2"), "map.csv",
                          "<param name='gear0' value='3'/>", "");
  CHECK(R.ok && R.final == 4);
  snprintf(extra, sizeof extra, dw, "200*pi/30");
  R = run_shift(5, "constant", CONST("10"), "constant", CONST("0.2"), "map.csv",
                "<param name='gear0' value='3'/>", extra);
  CHECK(R.ok && R.final == 3 && R.changes == 0);
  /* -200 rpm: 13.5 m/s, pedal 0.05 from 2nd (present) ends in 5th without it (6th's 1203 rpm
   * is below 1295.5 rpm); with it 6th needs max(1200 - 200 + 95.5, 1000) = 1095.5 rpm: 6th */
  snprintf(extra, sizeof extra, dw, "-200*pi/30");
  R = run_shift(5, "constant", CONST("13.5"), "constant", CONST("0.05"), "map.csv",
                "<param name='gear0' value='2'/>", extra);
  CHECK(R.ok && R.final == 6);
  /* forced downshift from 6th at 8 m/s: to 4th (1069 rpm >= 1040) without dw; with +200 rpm
   * 4th's minimum is 1240 rpm, so 3rd (1426 rpm >= 1160) */
  snprintf(extra, sizeof extra, dw, "200*pi/30");
  R = run_shift(3, "constant", CONST("8"), "constant", CONST("0.1"), "map.csv",
                "<param name='gear0' value='6'/>", extra);
  CHECK(R.ok && R.first_new == 3 && R.final == 3);
  /* the limits stay within idle_speed .. redline: a huge negative offset leaves them at
   * idle_speed (700 rpm): 6th at 8 m/s (713 rpm) is then kept; a huge positive one puts
   * every minimum at the redline and nothing feasible: no shift, no failure */
  snprintf(extra, sizeof extra, dw, "-1e4*pi/30");
  R = run_shift(3, "constant", CONST("8"), "constant", CONST("0.1"), "map.csv",
                "<param name='gear0' value='6'/><param name='idle_speed' value='700[rpm]'/>",
                extra);
  CHECK(R.ok && R.changes == 0 && R.final == 6);
  snprintf(extra, sizeof extra, dw, "1e4*pi/30");
  R = run_shift(3, "constant", CONST("10"), "constant", CONST("0.2"), "map.csv", "", extra);
  CHECK(R.ok && R.changes == 0 && R.final == 1);
}

static void alphashift_errors(void) {
  char xml[4096];
#define AS_ERR(params)                                                                        \
  (snprintf(xml, sizeof xml,                                                                  \
            "<diagram format='1'><block name='c' type='constant'><param name='value' value='1'/>" \
            "</block><block name='sh' type='alphashift'>%s</block><wire from='c' to='sh.v "      \
            "sh.accel sh.gear'/></diagram>", params),                                          \
   err_in_dir(xml))
#define AS_BASE "<param name='final_drive' value='3.5'/><param name='radius' value='0.3'/>"
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='map.csv'/>"), "missing required parameter 'ratios'");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='map.csv'/><param name='ratios' value='[4 2.5 2.5]'/>"),
            "gear 3 ratio 2.5 is not below gear 2's 2.5");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='map.csv'/><param name='ratios' value='[4 -1]'/>"),
            "ratios must be > 0");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='map.csv'/><param name='ratios' value='[4 2]'/>"
                   "<param name='reserve' value='1'/>"),
            "parameter 'reserve': must be in [0, 1)");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='map.csv'/><param name='ratios' value='[4 2]'/>"
                   "<param name='gear0' value='3'/>"),
            "parameter 'gear0': must be 1..2");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='nomap.csv'/><param name='ratios' value='[4 2]'/>"),
            "missing data file");
  write_file("nowot.csv", "speed[rpm],torque[N*m],fuel[g/s]\n1000,0,1\n1000,100,2\n2000,0,2\n2000,100,4\n");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='nowot.csv'/><param name='ratios' value='[4 2]'/>"),
            "wot");
  write_file("holes.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m]\n1000,0,1,100\n1000,100,2,100\n"
                          "2000,0,2,120\n");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='holes.csv'/><param name='ratios' value='[4 2]'/>"),
            "holes.csv:4: incomplete grid: no row for (speed[rpm]=2000, torque[N*m]=100)");
  write_file("badwot.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m]\n1000,0,1,100\n1000,100,2,90\n"
                           "2000,0,2,120\n2000,100,4,120\n");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='badwot.csv'/><param name='ratios' value='[4 2]'/>"),
            "badwot.csv:3: wot[N*m] is 90 here but 100 on line 2, at the same speed");
  write_file("zerowot.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m]\n1000,0,1,0\n1000,100,2,0\n"
                            "2000,0,2,120\n2000,100,4,120\n");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='zerowot.csv'/><param name='ratios' value='[4 2]'/>"),
            "zerowot.csv': wot must be > 0 (speed 1000 rpm has 0 N*m)");
  /* a map whose speed range leaves no room: redline 2000 - 650 rpm */
  write_file("narrow.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m]\n1000,0,1,100\n1000,100,2,100\n"
                           "2000,0,2,120\n2000,100,4,120\n");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='narrow.csv'/><param name='ratios' value='[4 2]'/>"),
            "no room to shift");
  CHECK_HAS(AS_ERR(AS_BASE "<param name='map' value='narrow.csv'/><param name='ratios' value='[4 2]'/>"
                   "<param name='scale' value='-1'/>"),
            "parameter 'scale': must be > 0 and finite");
}

/* ---- shift_table ------------------------------------------------------------------------- */

/* 3 speeds; pedal 0..1: up 1->2 at 3..6 m/s, 2->3 at 8..14; down 2->1 at 2..4, 3->2 at 6..11.
 * Pedal 0.5: up at 4.5 and 11 m/s, down at 3 and 8.5 m/s. Speed: a triangle 0 -> 20 -> 0 m/s
 * over 40 s (1 m/s^2). */
static const char *table_xml =
    "<diagram format='1'><solver step='0.01' stop='40'/>"
    "<block name='up' type='ramp'/><block name='dn' type='ramp'><param name='start' value='20'/>"
    "<param name='slope' value='-2'/></block><block name='v' type='sum'><param name='signs' value='++'/></block>"
    "<block name='p' type='constant'><param name='value' value='0.5'/></block>"
    "<block name='st' type='shift_table'>%s</block>"
    "<wire from='up' to='v.u1'/><wire from='dn' to='v.u2'/><wire from='v' to='st.v'/>"
    "<wire from='p' to='st.accel'/><wire from='st' to='st.gear'/></diagram>";

static void table_events(const char *params) {
  char xml[4096];
  snprintf(xml, sizeof xml, table_xml, params);
  ts_sim *s = load_ok(xml);
  if (!s) return;
  int g = ts_trace(s, "st", 0);
  if (!ts_run_ok(s)) return ts_free(s);
  double t_ev[8];
  int g_ev[8], n = 0;
  for (long k = 1; k < s->n && n < 8; k++)
    if (s->v[g][k] != s->v[g][k - 1]) t_ev[n] = s->t[k], g_ev[n++] = (int)s->v[g][k];
  CHECK(n == 4);
  if (n == 4) {
    /* decided at the first step beyond the threshold, output one step later */
    CHECK(g_ev[0] == 2 && t_ev[0] > 4.5 && t_ev[0] <= 4.53);
    CHECK(g_ev[1] == 3 && t_ev[1] > 11 && t_ev[1] <= 11.03);
    CHECK(g_ev[2] == 2 && t_ev[2] > 31.5 && t_ev[2] <= 31.53);
    CHECK(g_ev[3] == 1 && t_ev[3] > 37 && t_ev[3] <= 37.03);
  }
  ts_free(s);
}

static void shift_table(void) {
  table_events("<param name='accel_bp' value='[0 1]'/><param name='upshift' value='[3 6; 8 14]'/>"
               "<param name='downshift' value='[2 4; 6 11]'/>");
  write_file("shift.csv", "accel,up1[mph],up2[mph],down2[mph],down3[mph]\n"
                          "0,6.71081,17.8955,4.47387,13.4216\n1,13.4216,31.3171,8.94775,24.6063\n");
  table_events("<param name='file' value='shift.csv'/>");
  /* hysteresis violated */
  char xml[4096];
  snprintf(xml, sizeof xml, table_xml,
           "<param name='accel_bp' value='[0 1]'/><param name='upshift' value='[3 6; 8 14]'/>"
           "<param name='downshift' value='[2 4; 9 11]'/>");
  CHECK_HAS(err_in_dir(xml), "at pedal 0 the downshift speed from gear 3 (9 m/s) is not below the "
                             "upshift speed from gear 2 (8 m/s)");
  snprintf(xml, sizeof xml, table_xml,
           "<param name='accel_bp' value='[0 1]'/><param name='upshift' value='[3 6; 8 14]'/>"
           "<param name='downshift' value='[2 4 5]'/>");
  CHECK_HAS(err_in_dir(xml), "parameter 'downshift': 3 values, but upshift has 4");
  snprintf(xml, sizeof xml, table_xml,
           "<param name='accel_bp' value='[1 0]'/><param name='upshift' value='[3 6; 8 14]'/>"
           "<param name='downshift' value='[2 4; 6 11]'/>");
  CHECK_HAS(err_in_dir(xml), "strictly increasing");
}

/* ---- lockup_control ---------------------------------------------------------------------- */

static double lock_at(int gear, const char *params, const char *shifting, double v) {
  char xml[2048];
  snprintf(xml, sizeof xml,
           "<diagram format='1'><solver stop='0.05'/>"
           "<block name='g' type='constant'><param name='value' value='%d'/></block>"
           "<block name='sh' type='constant'><param name='value' value='%s'/></block>"
           "<block name='v' type='constant'><param name='value' value='%g'/></block>"
           "<block name='lk' type='lockup_control'>%s</block>"
           "<wire from='g' to='lk.gear'/><wire from='sh' to='lk.shifting'/><wire from='v' to='lk.v'/>"
           "</diagram>", gear, shifting, v, params);
  ts_sim *s = load_ok(xml);
  if (!s) return NAN;
  int l = ts_trace(s, "lk", 0);
  double r = ts_run_ok(s) ? ts_last(s, l) : NAN;
  ts_free(s);
  return r;
}

static void lockup(void) {
  /* present: locked from 3rd, open at 2nd and below; future: 2nd and 1st */
  const double present[] = {0, 0, 1, 1, 1, 1}, future[] = {0, 1, 1, 1, 1, 1};
  for (int g = 1; g <= 6; g++) {
    CHECK(lock_at(g, "", "0", 10) == present[g - 1]);
    CHECK(lock_at(g, "<param name='vintage' value='past'/>", "0", 10) == present[g - 1]);
    CHECK(lock_at(g, "<param name='vintage' value='future'/>", "0", 10) == future[g - 1]);
  }
  /* while shifting: holds (lock0 here), or opens with unlock_shifting */
  CHECK(lock_at(4, "<param name='lock0' value='true'/>", "1", 10) == 1);
  CHECK(lock_at(4, "", "1", 10) == 0);
  CHECK(lock_at(4, "<param name='lock0' value='true'/><param name='unlock_shifting' value='true'/>",
                "1", 10) == 0);
  CHECK(lock_at(0, "<param name='lock0' value='true'/>", "0", 10) == 1); /* neutral: as shifting */
  /* minimum speed */
  CHECK(lock_at(4, "<param name='v_min' value='5'/>", "0", 4) == 0);
  CHECK(lock_at(4, "<param name='v_min' value='5'/>", "0", 6) == 1);
  /* a wider band: gears in between hold the last command */
  CHECK(lock_at(3, "<param name='locked_gear' value='4'/><param name='lock0' value='true'/>", "0", 10) == 1);
  CHECK(lock_at(3, "<param name='locked_gear' value='4'/>", "0", 10) == 0);
  CHECK_HAS(ts_error("<diagram format='1'><block name='g' type='constant'><param name='value' value='1'/>"
                     "</block><block name='lk' type='lockup_control'><param name='locked_gear' value='2'/>"
                     "<param name='unlocked_gear' value='2'/></block><wire from='g' to='lk.gear'/></diagram>"),
            "parameter 'unlocked_gear': the always-unlocked gear (2) must be below the always-locked gear (2)");
}

/* ---- driver errors ------------------------------------------------------------------------ */

static void driver_errors(void) {
  const char *fmt = "<diagram format='1'><block name='c' type='constant'><param name='value' value='1'/>"
                    "</block><block name='d' type='driver'>%s</block><wire from='c' to='d.v_ahead d.v'/></diagram>";
  char xml[1024];
  snprintf(xml, sizeof xml, fmt, "<param name='Kp' value='-1'/>");
  CHECK_HAS(ts_error(xml), "parameter 'Kp': must be >= 0");
  snprintf(xml, sizeof xml, fmt, "<param name='hold_brake' value='1.5'/>");
  CHECK_HAS(ts_error(xml), "parameter 'hold_brake': must be in 0..1");
  snprintf(xml, sizeof xml, fmt, "<param name='demand' value='acceleration'/>");
  CHECK_HAS(ts_error(xml), "parameter 'mass': demand acceleration needs the mass");
  snprintf(xml, sizeof xml, fmt, "<param name='demand' value='acceleration'/><param name='mass' value='1500'/>");
  CHECK_HAS(ts_error(xml), "demand acceleration needs the F_max input connected");
}

/* demand acceleration: a vehicle whose tractive force is accel x 6000 N (F_min = 0) follows a
 * ramp to 20 m/s at 1 m/s^2 and holds it against road load; the feed-forward does the work, so
 * the error stays small, and the held speed needs the road load's pedal exactly */
static void driver_acceleration(void) {
  const char *xml =
      "<diagram format='1'><solver step='0.01' stop='40'/>"
      "<block name='cyc' type='ramp'><param name='slope' value='1'/><param name='start' value='5'/></block>"
      "<block name='lim' type='saturation'><param name='upper' value='20'/></block>"
      "<block name='d' type='driver'><param name='demand' value='acceleration'/>"
      "<param name='mass' value='1500'/><param name='A' value='150'/><param name='C' value='0.4'/></block>"
      "<block name='fmax' type='constant'><param name='value' value='6000'/></block>"
      "<block name='force' type='gain'><param name='k' value='6000'/></block>"
      "<block name='brk' type='brake'><param name='mass' value='1500'/></block>"
      "<block name='body' type='vehicle_body'><param name='m_dyn' value='1500'/>"
      "<param name='A' value='150'/><param name='C' value='0.4'/></block>"
      "<wire from='cyc' to='lim'/><wire from='lim' to='d.v_ahead'/>"
      "<wire from='body.v' to='d.v'/><wire from='fmax' to='d.F_max'/>"
      "<wire from='d.accel' to='force'/><wire from='force' to='body.F'/>"
      "<wire from='d.brake' to='brk'/><wire from='brk' to='body.F_brake'/></diagram>";
  ts_sim *s = ts_load(xml);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", ts_last_error);
    return;
  }
  int v = ts_trace(s, "body.v", 0), a = ts_trace(s, "d.accel", 0), t = ts_trace(s, "lim", 0);
  CHECK(ts_run(s) == 0);
  double worst = 0;
  for (long k = 0; k < s->n; k++) worst = tl_worst(worst, fabs(s->v[t][k] - s->v[v][k]));
  CHECK(worst < 0.3);                            /* m/s, through the ramp's corners */
  CHECK_NEAR(ts_last(s, v), 20, 1e-3);
  CHECK_NEAR(ts_last(s, a), (150 + 0.4 * 400) / 6000.0, 1e-4); /* road load / F_max */
  ts_free(s);
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  driver_acceleration();
  write_file("cycle.csv", cycle_csv);
  write_map("map.csv", 0);
  driver_follow();
  driver_full_throttle();
  alphashift_steady();
  alphashift_vintage();
  alphashift_forced_demand();
  alphashift_no_hunting();
  alphashift_dw();
  alphashift_errors();
  shift_table();
  lockup();
  driver_errors();
  remove_dir();
  return tl_done("test_controllers");
}
