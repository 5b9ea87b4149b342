/* test_ports.c: the Camry with each effect port of its vehicle subsystem driven over a UDDS:
 * the energy audit still closes and fuel moves the expected way (doc/vehicle-model.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "blocks.h"
#include "pr_run.h"
#include "testlib.h"

#define RPM (M_PI / 30)
#define T_END 1369.0 /* the UDDS */

static char top[2048], data_dir[4096], tmpdir[64];

/* One run of a variant: the audit over 0..T_END, the fuel, the gears, the DFCO time. */
typedef struct result {
  int ok;
  pr_audit a;
  double fuel_kg, dist_m;
  pr_trace tr;   /* owned */
  int up, down;
  double cut_s;  /* time in DFCO over the run (from the variant's cut_time log) */
} result;

/* The whole text of file path (malloc'd), or NULL. */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s) s[n] = '\0';
  fclose(f);
  return s;
}

/* diagrams/vehicles/camry_2018.xml with its relative paths made absolute and extra (effect
 * blocks and wires to the vehicle instance's ports) before </diagram>, written to out. A
 * time-in-DFCO integrator is always added, logged as cut_time. */
static int write_variant(const char *out, const char *extra) {
  char src[4200];
  snprintf(src, sizeof src, "%s/diagrams/vehicles/camry_2018.xml", top);
  char *s = slurp(src);
  if (!s) return -1;
  FILE *f = fopen(out, "w");
  if (!f) {
    free(s);
    return -1;
  }
  char *end = strstr(s, "</diagram>");
  for (char *p = s; p < end; p++) {
    if (p[0] == '"' && !strncmp(p + 1, "../", 3)) {
      fprintf(f, "\"%s/diagrams/vehicles/", top);
      continue;
    }
    fputc(*p, f);
  }
  fprintf(f, "<block name='cut' type='integrator'/><wire from='vehicle.dfco' to='cut'/>"
             "<log signal='cut' as='cut_time'/>\n%s\n</diagram>\n", extra);
  fclose(f);
  free(s);
  return 0;
}

/* The last value of column name in a log CSV (NAN if absent). */
static double last_value(const char *csv, const char *name) {
  char *s = slurp(csv);
  if (!s) return NAN;
  int col = -1, k = 0;
  const char *p = s;
  for (; *p && *p != '\n'; k++) {
    const char *q = p;
    while (*q && *q != ',' && *q != '\n') q++;
    if ((size_t)(q - p) >= strlen(name) && !strncmp(p, name, strlen(name)) &&
        (p[strlen(name)] == '[' || p[strlen(name)] == ',' || p[strlen(name)] == '\n'))
      col = k;
    p = *q == ',' ? q + 1 : q;
  }
  double v = NAN;
  char *last = strrchr(s, '\n');
  while (last && last > s && last[1] == '\0') { /* the final newline: the line before */
    *last = '\0';
    last = strrchr(s, '\n');
  }
  if (col >= 0 && last) {
    p = last + 1;
    for (int i = 0; i < col && p; i++) {
      p = strchr(p, ',');
      if (p) p++;
    }
    if (p) v = strtod(p, NULL);
  }
  free(s);
  return v;
}

static result run_variant(const char *name, const char *extra, const result *base) {
  result R = {0};
  char xml[256], csv[256], cyc[4200];
  snprintf(xml, sizeof xml, "%s/%s.xml", tmpdir, name);
  snprintf(csv, sizeof csv, "%s/%s.csv", tmpdir, name);
  snprintf(cyc, sizeof cyc, "%s/cycles/udds_mph.csv", data_dir);
  if (write_variant(xml, extra)) {
    fprintf(stderr, "%s: cannot write %s\n", name, xml);
    return R;
  }
  pr_vehicle v = {xml, bk_registry, NULL, 0, NULL};
  bd_err e = {0};
  pr_model *pm = pr_model_load(&v, cyc, T_END, &e);
  if (!pm) {
    fprintf(stderr, "%s: %s\n", name, e.msg);
    return R;
  }
  pr_run r;
  if (pr_model_run(pm, 1e9, 0, T_END, csv, &r, &e)) {
    fprintf(stderr, "%s: %s\n", name, e.msg);
    pr_model_free(pm);
    return R;
  }
  pr_audit_add(&R.a, r.audit0, r.audit1, r.audit_connected);
  pr_audit_compute(&R.a);
  R.fuel_kg = pr_trace_at(&r.tr, r.tr.m_fuel, T_END) - pr_trace_at(&r.tr, r.tr.m_fuel, 0);
  R.dist_m = pr_trace_at(&r.tr, r.tr.x, T_END) - pr_trace_at(&r.tr, r.tr.x, 0);
  pr_shifts_count(r.tr.t, r.tr.gear, r.tr.n, 0, T_END, &R.up, &R.down);
  R.cut_s = last_value(csv, "cut_time");
  R.tr = r.tr;       /* keep the trace */
  r.tr = (pr_trace){0};
  pr_run_free(&r);
  pr_model_free(pm);
  unlink(xml);
  unlink(csv);
  R.ok = 1;
  printf("%-10s fuel %8.3f g (%+7.3f %%), conservation %.4f %%, effects %9.1f kJ, cut %6.2f s, "
         "shifts %d up %d down\n",
         name, 1e3 * R.fuel_kg, base ? 100 * (R.fuel_kg / base->fuel_kg - 1) : 0.0,
         R.a.conservation_pct, R.a.effects_J / 1e3, R.cut_s, R.up,
         R.down);
  return R;
}

/* the audit closes within 0.02 % (the test_vehicles criterion) */
static void closes(const char *name, const result *R) {
  if (!(fabs(R->a.conservation_pct - 100) < 0.02))
    fprintf(stderr, "%s: energy conservation %.5f %%\n", name, R->a.conservation_pct);
  CHECK(fabs(R->a.conservation_pct - 100) < 0.02);
}

static double pct(const result *R, const result *B) { return 100 * (R->fuel_kg / B->fuel_kg - 1); }

int main(void) {
  const char *t = getenv("top_srcdir");
  snprintf(top, sizeof top, "%s", t && *t ? t : ".");
  if (top[0] != '/') { /* the variants live in /tmp: absolute paths */
    char cwd[1024], rel[sizeof top];
    snprintf(rel, sizeof rel, "%s", top);
    if (getcwd(cwd, sizeof cwd)) snprintf(top, sizeof top, "%.1000s/%.1000s", cwd, rel);
  }
  snprintf(data_dir, sizeof data_dir, "%s/data", top);
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_ports_XXXXXX");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 99;
  }

  result B = run_variant("base", "", NULL);
  CHECK(B.ok);
  if (!B.ok) return tl_done("test_ports");
  closes("base", &B);
  CHECK(!pr_audit_has_effects(&B.a) && B.a.effects_J == 0); /* wired, exactly 0 */
  CHECK(B.cut_s > 10);

#define CONST(n, v) "<block name='" n "' type='constant'><param name='value' value='" v "'/></block>"
#define WIRE(f, to) "<wire from='" f "' to='" to "'/>"

  /* fuel_adj 0.05: exactly 5 % more fuel, nothing else changed */
  result R = run_variant("fuel_adj", CONST("fx", "0.05") WIRE("fx", "vehicle.fuel_adj"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("fuel_adj", &R);
    CHECK_NEAR(R.fuel_kg / B.fuel_kg, 1.05, 1e-12);
    CHECK_NEAR(R.a.fuel_J / B.a.fuel_J, 1.05, 1e-12);
    CHECK(R.a.engine_J == B.a.engine_J && R.a.total_loss_J == B.a.total_loss_J);
    int same = R.tr.n == B.tr.n;
    for (long k = 0; same && k < R.tr.n; k++)
      same = R.tr.v[k] == B.tr.v[k] && R.tr.gear[k] == B.tr.gear[k] &&
             R.tr.w_eng[k] == B.tr.w_eng[k] && R.tr.T_eng[k] == B.tr.T_eng[k];
    CHECK(same);
    CHECK(R.cut_s == B.cut_s);
  }
  pr_trace_free(&R.tr);

  /* T_load: 300 W at the crank (300 / engine speed, the speed kept >= 20 rad/s for the
   * division; the engine idles at 68 rad/s and dips to about 48 at launches): more fuel; its
   * work, 300 W x 1369 s, is the audit's effects line */
  R = run_variant("T_load",
                  CONST("p", "300") CONST("wmin", "20")
                  "<block name='wl' type='minmax'><param name='function' value='max'/></block>"
                  "<block name='tl' type='product'><param name='ops' value='*/'/></block>"
                  WIRE("vehicle.w_engine", "wl.u1") WIRE("wmin", "wl.u2") WIRE("p", "tl.u1")
                  WIRE("wl", "tl.u2") WIRE("tl", "vehicle.T_load"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("T_load", &R);
    CHECK(pct(&R, &B) > 1);
    CHECK(pr_audit_has_effects(&R.a));
    CHECK_NEAR(R.a.effects_J, 300 * T_END, 1e-6 * 300 * T_END);
    CHECK_NEAR(R.a.acc_elec_J, B.a.acc_elec_J, 0.01 * B.a.acc_elec_J); /* not an accessory */
  }
  pr_trace_free(&R.tr);

  /* F_road +50 N: more fuel; its work 50 N x distance in the effects line */
  R = run_variant("F_road", CONST("fr", "50") WIRE("fr", "vehicle.F_road"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("F_road", &R);
    CHECK(pct(&R, &B) > 0.5);
    CHECK_NEAR(R.a.effects_J, 50 * R.dist_m, 1e-9 * 50 * R.dist_m);
    CHECK_NEAR(R.dist_m, B.dist_m, 1e-3 * B.dist_m); /* still on the trace */
  }
  pr_trace_free(&R.tr);

  /* m_extra +100 kg: more fuel (more kinetic energy to the brakes) */
  R = run_variant("m_extra", CONST("mx", "100") WIRE("mx", "vehicle.m_extra"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("m_extra", &R);
    CHECK(pct(&R, &B) > 0.5);
    CHECK(R.a.brakes_J > B.a.brakes_J);
  }
  pr_trace_free(&R.tr);

  /* grade +0.01 rad: more fuel; the gradient line is m g sin(0.01) x distance (m = etw) */
  R = run_variant("grade", CONST("gr", "0.01") WIRE("gr", "vehicle.grade"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("grade", &R);
    CHECK(pct(&R, &B) > 2);
    const double m = 3625 * 0.45359237;
    CHECK_NEAR(R.a.gradient_J, m * 9.80665 * sin(0.01) * R.dist_m, 1e-6 * R.a.gradient_J);
  }
  pr_trace_free(&R.tr);

  /* tc_slip 30 rpm while locked: the engine turns faster at the same torque: more fuel, and
   * the slip's loss in the launch line */
  R = run_variant("tc_slip", CONST("sl", "30*pi/30") WIRE("sl", "vehicle.tc_slip"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("tc_slip", &R);
    CHECK(pct(&R, &B) > 0.1);
    CHECK(R.a.launch_J > B.a.launch_J);
  }
  pr_trace_free(&R.tr);

  /* tc_open 1 at stops (standing with the brake on): neutral idle, less fuel */
  R = run_variant("tc_open",
                  CONST("vs", "0.1") CONST("zero", "0")
                  "<block name='stopped' type='relational'><param name='op' value='lt'/></block>"
                  "<block name='braking' type='relational'><param name='op' value='gt'/></block>"
                  "<block name='at_stop' type='logic'><param name='op' value='and'/></block>"
                  WIRE("vehicle.v", "stopped.u1") WIRE("vs", "stopped.u2")
                  WIRE("vehicle.brake", "braking.u1") WIRE("zero", "braking.u2")
                  WIRE("stopped", "at_stop.u1") WIRE("braking", "at_stop.u2")
                  WIRE("at_stop", "vehicle.tc_open"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("tc_open", &R);
    CHECK(pct(&R, &B) < -0.5);
    CHECK_NEAR(R.dist_m, B.dist_m, 1e-3 * B.dist_m); /* launches still follow the trace */
  }
  pr_trace_free(&R.tr);

  /* shift_dw -200 rpm: other shift points, another gear sequence */
  R = run_variant("shift_dw", CONST("dw", "-200*pi/30") WIRE("dw", "vehicle.shift_dw"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("shift_dw", &R);
    long differ = 0;
    for (long k = 0; k < R.tr.n && k < B.tr.n; k++) differ += R.tr.gear[k] != B.tr.gear[k];
    CHECK(differ > 1000); /* more than 10 s in another gear */
    CHECK(R.up != B.up || R.down != B.down);
  }
  pr_trace_free(&R.tr);

  /* dfco_dw -300 rpm: the cut is enabled and held to lower speeds: more time in DFCO */
  R = run_variant("dfco_dw", CONST("dw", "-300*pi/30") WIRE("dw", "vehicle.dfco_dw"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("dfco_dw", &R);
    CHECK(R.cut_s > B.cut_s + 5);
    CHECK(pct(&R, &B) < 0);
  }
  pr_trace_free(&R.tr);

  /* dfco_dt +1 s: a longer delay, less time in DFCO, more fuel */
  R = run_variant("dfco_dt", CONST("dt", "1") WIRE("dt", "vehicle.dfco_dt"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("dfco_dt", &R);
    CHECK(R.cut_s < B.cut_s - 5);
    CHECK(pct(&R, &B) > 0);
  }
  pr_trace_free(&R.tr);

  /* slip_gain 1: twice the tire slip, about twice its loss, more fuel */
  R = run_variant("slip_gain", CONST("sg", "1") WIRE("sg", "vehicle.slip_gain"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("slip_gain", &R);
    CHECK(pct(&R, &B) > 0);
    CHECK(R.a.tire_slip_J > 1.8 * B.a.tire_slip_J && R.a.tire_slip_J < 2.2 * B.a.tire_slip_J);
  }
  pr_trace_free(&R.tr);

  /* T_drag 2 N*m: more spin loss, more fuel */
  R = run_variant("T_drag", CONST("td", "2") WIRE("td", "vehicle.T_drag"), &B);
  CHECK(R.ok);
  if (R.ok) {
    closes("T_drag", &R);
    CHECK(pct(&R, &B) > 0.2);
    CHECK(R.a.spin_J > B.a.spin_J + 100e3);
  }
  pr_trace_free(&R.tr);

  pr_trace_free(&B.tr);
  rmdir(tmpdir);
  return tl_done("test_ports");
}
