/* test_meas.c: the measured-test reader pr_meas: the Argonne D3 Camry files (runs, soak,
 * recognised UDDS, bags against camry_d3_phase_summary.csv, the spike), generic and named
 * columns, synthetic cycle files, --phases, and one case per error class. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pr_cycle.h"
#include "pr_fuel.h"
#include "pr_meas.h"
#include "testlib.h"

#define MPH PR_M_PER_S_PER_MPH
#define D3 "data/measured/anl_d3_2018_toyota_camry_xle/"

static char src_buf[4096];
static const char *src(const char *rel) {
  const char *top = getenv("top_srcdir");
  snprintf(src_buf, sizeof src_buf, "%s/%s", top && *top ? top : ".", rel);
  return src_buf;
}

static char cyc_path[3][4096];
static const char *refs[4];

static void init_refs(void) {
  static const char *names[3] = {"data/cycles/udds_mph.csv", "data/cycles/hwfet_mph.csv",
                                 "data/cycles/us06_mph.csv"};
  for (int i = 0; i < 3; i++) {
    snprintf(cyc_path[i], sizeof cyc_path[i], "%s", src(names[i]));
    refs[i] = cyc_path[i];
  }
  refs[3] = NULL;
}

/* ---- temporary files ---------------------------------------------------------------------- */

static char tmpdir[64];
static char tmp_paths[64][128];
static int ntmp;

static const char *tmp_file(const char *name) {
  if (ntmp >= 64) abort();
  snprintf(tmp_paths[ntmp], sizeof tmp_paths[ntmp], "%s/%s", tmpdir, name);
  return tmp_paths[ntmp++];
}

static const char *write_text(const char *name, const char *text) {
  const char *p = tmp_file(name);
  FILE *f = fopen(p, "w");
  if (!f) abort();
  fputs(text, f);
  fclose(f);
  return p;
}

/* n rows "i,10,1,x" (10 mph, 1 g/s) under a header, row k (0-based; file line k + 2) replaced
 * by `row` when k >= 0. */
static const char *gen(const char *name, const char *header, int n, int k, const char *row) {
  const char *p = tmp_file(name);
  FILE *f = fopen(p, "w");
  if (!f) abort();
  fprintf(f, "%s\n", header ? header : "time[s],speed[mph],fuel[g/s],note");
  for (int i = 0; i < n; i++) {
    if (i == k)
      fprintf(f, "%s\n", row);
    else
      fprintf(f, "%d,10,1,x\n", i);
  }
  fclose(f);
  return p;
}

/* Read and expect an error containing every given substring (NULL-terminated); the result
 * must be left empty. */
static void expect_err(const char *path, const pr_meas_opts *o, ...) {
  pr_meas m;
  bd_err e = {0};
  memset(&m, 0x5a, sizeof m);
  CHECK(pr_meas_read(path, o, &m, &e) == -1);
  CHECK(e.set);
  CHECK(m.n == 0 && m.t == NULL && m.path == NULL && m.nrun == 0 && m.nphase == 0);
  va_list ap;
  va_start(ap, o);
  for (const char *s; (s = va_arg(ap, const char *)) != NULL;) CHECK_HAS(e.msg, s);
  va_end(ap);
  pr_meas_free(&m);
}

/* ---- the D3 Camry files against the summary ----------------------------------------------- */

/* One row of camry_d3_phase_summary.csv with a time window. */
typedef struct summary_row {
  char test[16];
  double t0, t1, dist_mi, fuel_g;
} summary_row;

static int read_summary(summary_row *rows, int max) {
  FILE *f = fopen(src(D3 "camry_d3_phase_summary.csv"), "r");
  CHECK(f != NULL);
  if (!f) return 0;
  char line[512];
  int n = 0;
  if (!fgets(line, sizeof line, f)) line[0] = '\0'; /* header */
  while (n < max && fgets(line, sizeof line, f)) {
    char *fld[12] = {0};
    int k = 0;
    for (char *p = line; k < 12;) { /* plain split: the file has no quoted commas */
      fld[k++] = p;
      p = strchr(p, ',');
      if (!p) break;
      *p++ = '\0';
    }
    if (k < 9 || !*fld[4]) continue; /* the composite row has no window */
    snprintf(rows[n].test, sizeof rows[n].test, "%s", fld[0]);
    rows[n].t0 = atof(fld[4]);
    rows[n].t1 = atof(fld[5]);
    rows[n].dist_mi = atof(fld[6]);
    rows[n].fuel_g = atof(fld[8]);
    n++;
  }
  fclose(f);
  return n;
}

/* Each summary row of test id against the integrals (fuel to 0.01 g at 0.743 g/cm^3, distance
 * to the summary's 4 decimals); returns the rows checked. */
static int check_summary(const pr_meas *m, const char *id) {
  summary_row rows[16];
  const int n = read_summary(rows, 16);
  int checked = 0;
  for (int i = 0; i < n; i++) {
    if (strcmp(rows[i].test, id)) continue;
    CHECK_NEAR(1e3 * pr_meas_fuel_kg(m, rows[i].t0, rows[i].t1), rows[i].fuel_g, 0.01);
    CHECK_NEAR(pr_meas_distance_m(m, rows[i].t0, rows[i].t1) / PR_M_PER_MI, rows[i].dist_mi,
               0.6e-4);
    checked++;
  }
  return checked;
}

static const pr_meas_phase *phase_named(const pr_meas *m, const char *name) {
  for (int i = 0; i < m->nphase; i++)
    if (!strcmp(m->phase[i].name, name)) return &m->phase[i];
  return NULL;
}

static void check_phase(const pr_meas *m, const char *name, int run, double t0, double t1) {
  const pr_meas_phase *p = phase_named(m, name);
  CHECK(p != NULL);
  if (!p) {
    fprintf(stderr, "  no phase %s\n", name);
    return;
  }
  CHECK(p->run == run);
  CHECK_NEAR(p->t0, t0, 1e-9);
  CHECK_NEAR(p->t1, t1, 1e-9);
}

static void d3_cold_ftp(void) {
  pr_meas_opts o = {0};
  o.density_kg_m3 = 743; /* the summary's 0.743 g/cm^3 */
  o.ref_cycles = refs;
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(src(D3 "61811011_Test_Data.txt"), &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(m.n == 3378);
  CHECK(!strcmp(m.col_time, "Time[s]") && !strcmp(m.col_speed, "Dyno_Spd[mph]") &&
        !strcmp(m.col_fuel, "Eng_FuelFlow_Direct_DI[ccps]"));
  CHECK(m.fuel_volumetric == 1);
  CHECK_NEAR(m.density_kg_m3, 743, 0);
  CHECK_NEAR(m.dt_s, 1, 1e-12);
  CHECK(!m.w_eng && !m.gear && !m.T_eng && !m.I_batt);
  CHECK(m.line[0] == 2 && m.line[m.n - 1] == 3379);
  /* row 2 of the file: 1.0 s, 1.158 cm^3/s, 0.001 mph */
  CHECK_NEAR(m.fuel[1], 1.158e-6 * 743, 1e-15);
  CHECK_NEAR(m.v[1], 0.001 * MPH, 1e-15);
  CHECK(m.nfuel_clipped == 0);
  /* cold UDDS from t = 0 to the engine stop after 1375 s, a soak, the hot UDDS from the
   * engine restart at 1972 s (fuel 0.0766 cm^3/s) to the end of the file */
  CHECK(m.nrun == 2);
  CHECK(m.run[0].i0 == 0 && m.run[0].i1 == 1375);
  CHECK_NEAR(m.run[0].t0, 0, 0);
  CHECK_NEAR(m.run[0].t1, 1375, 0);
  CHECK_NEAR(m.run[0].soak_s, -1, 0);
  CHECK_NEAR(m.run[1].t0, 1972, 0);
  CHECK_NEAR(m.run[1].t1, 3377, 0);
  CHECK(m.run[1].i1 == m.n - 1);
  CHECK_NEAR(m.run[1].soak_s, 1972 - 1375, 0); /* about the FTP's 10 minutes */
  for (int r = 0; r < 2; r++) {
    CHECK(!strcmp(m.run[r].cycle, "udds"));
    CHECK(m.run[r].cycle_rms_mps > 0 && m.run[r].cycle_rms_mps < 0.46 * MPH);
  }
  CHECK_NEAR(m.run[0].cycle_shift_s, 0, 0);
  CHECK_NEAR(m.run[1].cycle_shift_s, 1974, 0); /* the summary's bag 3 start */
  CHECK(m.nphase == 4);
  check_phase(&m, "bag1", 0, 0, 505);
  check_phase(&m, "bag2", 0, 505, 1369);
  check_phase(&m, "bag3", 1, 1974, 2479);
  check_phase(&m, "bag4", 1, 2479, 3343);
  CHECK(check_summary(&m, "61811011") == 6);
  /* the bags are the integrals over the phases */
  const pr_meas_phase *b3 = phase_named(&m, "bag3");
  if (b3) CHECK_NEAR(1e3 * pr_meas_fuel_kg(&m, b3->t0, b3->t1), 255.15, 0.01);
  CHECK(m.nspike == 0 && m.nspike_total == 0);
  /* integrals: additive, zero-length, clipped to the data */
  CHECK_NEAR(pr_meas_fuel_kg(&m, 0, 1000.5) + pr_meas_fuel_kg(&m, 1000.5, 3377),
             pr_meas_fuel_kg(&m, -50, 4000), 1e-12);
  CHECK_NEAR(pr_meas_fuel_kg(&m, 10, 10), 0, 0);
  CHECK_NEAR(pr_meas_distance_m(&m, 1500, 1900), 0, 0); /* the soak */
  /* half a second: the trapezoid of the interpolated ends, 1.0-1.5 s */
  const double f15 = 0.5 * (1.158 + 2.019) * 1e-6 * 743;
  CHECK_NEAR(pr_meas_fuel_kg(&m, 1, 1.5), 0.25 * (1.158e-6 * 743 + f15), 1e-15);
  pr_meas_free(&m);
  CHECK(m.t == NULL && m.n == 0);
  pr_meas_free(&m); /* twice is harmless */
  pr_meas_free(NULL);
}

static void d3_warm_udds(void) {
  pr_meas_opts o = {0};
  o.density_kg_m3 = 743;
  o.ref_cycles = refs;
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(src(D3 "61811012_Test_Data.txt"), &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(m.n == 1404);
  CHECK(m.nrun == 1);
  CHECK_NEAR(m.run[0].t0, 0, 0);
  CHECK_NEAR(m.run[0].t1, 1403, 0);
  CHECK(!strcmp(m.run[0].cycle, "udds"));
  CHECK(m.run[0].cycle_rms_mps < 0.46 * MPH);
  CHECK_NEAR(m.run[0].cycle_shift_s, 0, 0);
  CHECK(m.nphase == 2);
  check_phase(&m, "bag1", 0, 0, 505);
  check_phase(&m, "bag2", 0, 505, 1369);
  CHECK(check_summary(&m, "61811012") == 3);
  /* the isolated 10.713 cm^3/s sample at t = 311 s (file line 313), kept in the data */
  CHECK(m.nspike == 1 && m.nspike_total == 1);
  CHECK(m.spike[0].i == 311 && m.spike[0].line == 313);
  CHECK_NEAR(m.spike[0].t_s, 311, 0);
  CHECK_NEAR(m.spike[0].fuel_kg_s, 10.713e-6 * 743, 1e-15);
  CHECK_NEAR(m.fuel[311], 10.713e-6 * 743, 1e-15);
  pr_meas_free(&m);
}

/* Without reference cycles: one phase per run; the density from fuels.csv. */
static void d3_no_refs(void) {
  pr_fuel fuel;
  bd_err e = {0};
  CHECK(pr_fuel_load(src("data/fuels.csv"), "tier2_cert", &fuel, &e) == 0);
  pr_meas_opts o = {0};
  o.density_kg_m3 = pr_fuel_density_kg_per_m3(&fuel);
  pr_meas m;
  CHECK(pr_meas_read(src(D3 "61811011_Test_Data.txt"), &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(m.nrun == 2 && m.nphase == 2);
  CHECK(!m.run[0].cycle[0] && !m.run[1].cycle[0]);
  CHECK_NEAR(m.run[1].cycle_shift_s, 1972, 0); /* t0 when not recognised */
  check_phase(&m, "run1", 0, 0, 1375);
  check_phase(&m, "run2", 1, 1972, 3377);
  /* bag 1 at the fuel's own density: the summary's 291.76 g scaled by 742.27 / 743 */
  CHECK_NEAR(m.density_kg_m3, 0.743 * PR_WATER_60F_KG_PER_M3, 1e-9);
  CHECK_NEAR(1e3 * pr_meas_fuel_kg(&m, 0, 505), 291.76 * m.density_kg_m3 / 743, 0.01);
  pr_meas_free(&m);
  /* a soak longer than the file's: one run over everything, soak included */
  o.soak_min_s = 1000;
  CHECK(pr_meas_read(src(D3 "61811011_Test_Data.txt"), &o, &m, &e) == 0);
  CHECK(m.nrun == 1 && m.nphase == 1);
  check_phase(&m, "run1", 0, 0, 3377);
  pr_meas_free(&m);
}

/* --phases on the cold FTP: exactly those, in file time. */
static void d3_user_phases(void) {
  pr_meas_opts o = {0};
  o.density_kg_m3 = 743;
  o.ref_cycles = refs;
  o.phases = "cold_udds:0-1369, hot-udds:1974-3343";
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(src(D3 "61811011_Test_Data.txt"), &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(m.nphase == 2);
  check_phase(&m, "cold_udds", 0, 0, 1369);
  check_phase(&m, "hot-udds", 1, 1974, 3343);
  CHECK(!strcmp(m.run[1].cycle, "udds")); /* runs are still recognised */
  /* the summary's "full UDDS" rows */
  CHECK_NEAR(1e3 * pr_meas_fuel_kg(&m, 0, 1369), 583.95, 0.01);
  CHECK_NEAR(1e3 * pr_meas_fuel_kg(&m, 1974, 3343), 562.58, 0.01);
  pr_meas_free(&m);
}

/* ---- generic files ------------------------------------------------------------------------ */

/* The generic names in g/s with the optional channels: run 1 0-99 s at 36 km/h with fuel
 * 0.5 + 0.01 t g/s, engine off 100-249 s (one -0.01 g/s reading), run 2 250-399 s at 20 km/h
 * and 0.8 g/s with a 50 s stop (280-330 s) with the engine off. */
static const char *generic_file(void) {
  const char *p = tmp_file("generic.csv");
  FILE *f = fopen(p, "w");
  if (!f) abort();
  fprintf(f, "# generic test\nt_s,vehicle_speed[km/h],fuel_rate[g/s],engine_speed[rpm],gear,"
             "Eng_Trq[N*m],battery_current[A],note\n");
  for (int i = 0; i < 400; i++) {
    double v = 0, fu = 0;
    if (i < 100) {
      v = 36;
      fu = 0.5 + 0.01 * i;
    } else if (i >= 250 && (i < 280 || i > 330)) {
      v = 20;
      fu = 0.8;
    }
    if (i == 150) fu = -0.01;
    fprintf(f, "%d,%g,%g,2000,3,50,-2.5,%s\n", i, v, fu, i % 2 ? "odd" : "even");
  }
  fclose(f);
  return p;
}

static void generic(void) {
  const char *path = generic_file();
  pr_meas_opts o = {0};
  o.density_kg_m3 = 743; /* not used: the fuel column is a mass flow */
  o.ref_cycles = refs;   /* nothing matches */
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(path, &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(m.n == 400 && m.line[0] == 3);
  CHECK(!strcmp(m.col_time, "t_s") && !strcmp(m.col_speed, "vehicle_speed[km/h]") &&
        !strcmp(m.col_fuel, "fuel_rate[g/s]"));
  CHECK(m.fuel_volumetric == 0);
  CHECK_NEAR(m.density_kg_m3, 0, 0);
  CHECK_NEAR(m.v[0], 10, 1e-12);
  CHECK_NEAR(m.fuel[10], 0.6e-3, 1e-15);
  CHECK(m.w_eng && m.gear && m.T_eng && m.I_batt);
  if (m.w_eng) CHECK_NEAR(m.w_eng[7], 2000 * 2 * M_PI / 60, 1e-9);
  if (m.gear) CHECK_NEAR(m.gear[7], 3, 0);
  if (m.T_eng) CHECK_NEAR(m.T_eng[7], 50, 0);
  if (m.I_batt) CHECK_NEAR(m.I_batt[7], -2.5, 0);
  CHECK(m.nfuel_clipped == 1);
  CHECK_NEAR(m.fuel[150], 0, 0);
  CHECK(m.nrun == 2);
  CHECK(m.run[0].i0 == 0 && m.run[0].i1 == 99 && m.run[1].i0 == 250 && m.run[1].i1 == 399);
  CHECK_NEAR(m.run[1].soak_s, 151, 0);
  CHECK(!m.run[0].cycle[0] && !m.run[1].cycle[0]);
  check_phase(&m, "run1", 0, 0, 99);
  check_phase(&m, "run2", 1, 250, 399);
  CHECK(m.nspike == 0);
  /* the integrals are exact for a linear signal, ends interpolated:
   * int_2.5^50.25 (0.5 + 0.01 t) dt g = 0.5 * 47.75 + 0.005 (50.25^2 - 2.5^2) */
  CHECK_NEAR(1e3 * pr_meas_fuel_kg(&m, 2.5, 50.25),
             0.5 * 47.75 + 0.005 * (50.25 * 50.25 - 2.5 * 2.5), 1e-12);
  CHECK_NEAR(pr_meas_distance_m(&m, 2.5, 50.25), 10 * 47.75, 1e-9);
  /* the whole file: 10 m/s for 99 s and the stop ramp, then 20 km/h for 29 + 69 s and three
   * half-second ramps */
  CHECK_NEAR(pr_meas_distance_m(&m, -100, 1000), 10 * 99 + 5 + 20 / 3.6 * (29 + 68 + 1.5),
             1e-9);
  pr_meas_free(&m);
  /* a shorter soak splits run 2 at the 50 s stop */
  o.soak_min_s = 30;
  CHECK(pr_meas_read(path, &o, &m, &e) == 0);
  CHECK(m.nrun == 3);
  CHECK(m.run[1].i1 == 279 && m.run[2].i0 == 331);
  CHECK_NEAR(m.run[2].soak_s, 331 - 279, 0);
  check_phase(&m, "run3", 2, 331, 399);
  pr_meas_free(&m);
}

/* Columns named by the options win over the recognised names; "-" skips a channel. */
static void named_columns(void) {
  const char *p = tmp_file("named.csv");
  FILE *f = fopen(p, "w");
  if (!f) abort();
  fprintf(f, "secs[s],roll[mph],ff[g/s],speed[mph],Eng_Spd[rpm],Gear\n");
  for (int i = 0; i < 20; i++) fprintf(f, "%g,%d,2,99,1500,x\n", 0.5 * i, 30 + i);
  fclose(f);
  pr_meas_opts o = {0};
  o.time_col = "secs";
  o.speed_col = "roll[mph]"; /* the full header works too */
  o.fuel_col = "ff";
  o.engine_speed_col = "-";
  o.gear_col = "-"; /* not numeric: read it and it is an error */
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK(!strcmp(m.col_time, "secs[s]") && !strcmp(m.col_speed, "roll[mph]") &&
        !strcmp(m.col_fuel, "ff[g/s]"));
  CHECK_NEAR(m.v[3], 33 * MPH, 1e-12);
  CHECK_NEAR(m.t[3], 1.5, 0);
  CHECK_NEAR(m.dt_s, 0.5, 0);
  CHECK(m.w_eng == NULL && m.gear == NULL);
  CHECK(m.nrun == 1 && m.nphase == 1);
  check_phase(&m, "run1", 0, 0, 9.5);
  CHECK_NEAR(pr_meas_fuel_kg(&m, 0, 9.5), 2e-3 * 9.5, 1e-15);
  pr_meas_free(&m);
  o.engine_speed_col = ""; /* "" does not read it either */
  o.time_col = "";         /* a required channel: "" recognises (secs is not a known name) */
  expect_err(p, &o, p, ":1: no time column: none of Time, time, t", NULL);
  o.time_col = "secs";
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.w_eng == NULL);
  pr_meas_free(&m);
  o.engine_speed_col = NULL; /* recognised: Eng_Spd */
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.w_eng != NULL);
  if (m.w_eng) CHECK_NEAR(m.w_eng[0], 1500 * 2 * M_PI / 60, 1e-9);
  pr_meas_free(&m);
  o.gear_col = NULL; /* recognised, and its text cells are an error */
  expect_err(p, &o, p, ":2: column 6 (Gear): not a number 'x'", NULL);
  o.gear_col = "Trans_Gear";
  expect_err(p, &o, p, ":1: gear column 'Trans_Gear' (--gear) not in the file (columns: "
             "secs[s], roll[mph], ff[g/s], speed[mph], Eng_Spd[rpm], Gear)", NULL);
  o.gear_col = "-";
  o.time_col = "Time";
  expect_err(p, &o, p, ":1: time column 'Time' (--time) not in the file (columns: secs[s]",
             NULL);
}

/* Synthetic tests from the cycles themselves: every phase name and the start offset. */
static void emit_trace(FILE *f, const pr_cycle *c, double *t, double dt, double lead_s,
                       double tail_s) {
  long h = 0;
  const double len = pr_cycle_end_s(c);
  for (double s = 0; s <= lead_s + len + tail_s + 1e-9; s += dt) {
    const double tc = s - lead_s;
    double v = 0;
    if (tc >= 0 && tc <= len) {
      while (h + 1 < c->n - 1 && c->t_s[h + 1] <= tc) h++;
      v = c->v_mps[h] + (c->v_mps[h + 1] - c->v_mps[h]) * (tc - c->t_s[h]) /
                            (c->t_s[h + 1] - c->t_s[h]);
    }
    fprintf(f, "%.3f,%.9f,0.5\n", *t, v);
    *t += dt;
  }
}

static void emit_soak(FILE *f, double *t, double dt, double len) {
  for (double s = 0; s < len; s += dt) {
    fprintf(f, "%.3f,0,0\n", *t);
    *t += dt;
  }
}

static void synthetic_cycles(void) {
  pr_cycle c[3];
  bd_err e = {0};
  for (int i = 0; i < 3; i++) CHECK(pr_cycle_read(refs[i], &c[i], &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  const char *p = tmp_file("cycles.csv");
  FILE *f = fopen(p, "w");
  if (!f) abort();
  fprintf(f, "time[s],speed[m/s],fuel[g/s]\n");
  double t = 0;
  /* 0.5 s samples: UDDS x3 (the second and third with 7.5 s and 30 s of idle first), HWFET x2,
   * US06, then 60 s of something else */
  const double dt = 0.5;
  emit_trace(f, &c[0], &t, dt, 0, 3);
  emit_soak(f, &t, dt, 600);
  emit_trace(f, &c[0], &t, dt, 7.5, 0);
  emit_soak(f, &t, dt, 130);
  emit_trace(f, &c[0], &t, dt, 30, 10);
  emit_soak(f, &t, dt, 200);
  emit_trace(f, &c[1], &t, dt, 12, 0);
  emit_soak(f, &t, dt, 200);
  emit_trace(f, &c[1], &t, dt, 0, 0);
  emit_soak(f, &t, dt, 200);
  emit_trace(f, &c[2], &t, dt, 3, 0);
  emit_soak(f, &t, dt, 200);
  for (int i = 0; i < 120; i++) {
    fprintf(f, "%.3f,%.9f,1\n", t, 13.0);
    t += dt;
  }
  fclose(f);
  pr_meas_opts o = {0};
  o.ref_cycles = refs;
  pr_meas m;
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  if (e.set) {
    fprintf(stderr, "%s\n", e.msg);
    return;
  }
  CHECK_NEAR(m.dt_s, 0.5, 1e-9);
  CHECK(m.nrun == 7);
  static const char *cyc[7] = {"udds", "udds", "udds", "hwfet", "hwfet", "us06", ""};
  static const double lead[7] = {0, 7.5, 30, 12, 0, 3, 0};
  for (int r = 0; r < m.nrun && r < 7; r++) {
    CHECK(!strcmp(m.run[r].cycle, cyc[r]));
    if (r < 6) {
      CHECK_NEAR(m.run[r].cycle_shift_s, m.run[r].t0 + lead[r], 1e-6);
      CHECK(m.run[r].cycle_rms_mps < 1e-6); /* the trace itself, sampled on its own lines */
    } else {
      CHECK_NEAR(m.run[r].cycle_rms_mps, 0, 0);
      CHECK_NEAR(m.run[r].cycle_shift_s, m.run[r].t0, 0);
    }
  }
  CHECK(m.nphase == 10);
  static const char *names[10] = {"bag1", "bag2", "bag3", "bag4", "udds3_a",
                                  "udds3_b", "hwfet", "hwfet_2", "us06", "run7"};
  for (int i = 0; i < m.nphase && i < 10; i++) CHECK(!strcmp(m.phase[i].name, names[i]));
  if (m.nrun == 7 && m.nphase == 10) {
    const double s1 = m.run[1].cycle_shift_s, s3 = m.run[3].cycle_shift_s;
    check_phase(&m, "bag3", 1, s1, s1 + 505);
    check_phase(&m, "bag4", 1, s1 + 505, s1 + 1369);
    check_phase(&m, "udds3_b", 2, m.run[2].cycle_shift_s + 505, m.run[2].cycle_shift_s + 1369);
    check_phase(&m, "hwfet", 3, s3, s3 + 765);
    check_phase(&m, "us06", 5, m.run[5].cycle_shift_s, m.run[5].cycle_shift_s + 600);
    check_phase(&m, "run7", 6, m.run[6].t0, m.run[6].t1);
    /* the phases' distances are the cycles' (7.4504 mi UDDS, bag 1 3.591 mi) */
    CHECK_NEAR(pr_meas_distance_m(&m, s1, s1 + 505), pr_cycle_distance_m(&c[0], 0, 505), 1e-6);
    CHECK_NEAR(pr_meas_distance_m(&m, s3, s3 + 765), pr_cycle_distance_m(&c[1], 0, 765), 1e-6);
    CHECK_NEAR(m.run[1].soak_s, 600 + 0.5, 1e-9); /* last sample before to first after */
    CHECK_NEAR(m.run[2].soak_s, 130 + 0.5, 1e-9);
  }
  pr_meas_free(&m);
  /* a run shorter than the cycle by more than 2 s is not recognised */
  p = tmp_file("short.csv");
  f = fopen(p, "w");
  if (!f) abort();
  fprintf(f, "time[s],speed[m/s],fuel[g/s]\n");
  t = 0;
  emit_trace(f, &c[1], &t, 1, 0, 0); /* HWFET 0-765 s */
  fclose(f);
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(!strcmp(m.run[0].cycle, "hwfet"));
  pr_meas_free(&m);
  /* the same cut at 762 s: 3 s short */
  const char *q = tmp_file("short2.csv");
  FILE *in = fopen(p, "r"), *out = fopen(q, "w");
  if (!in || !out) abort();
  char line[128];
  for (int i = 0; i < 1 + 763 && fgets(line, sizeof line, in); i++) fputs(line, out);
  fclose(in);
  fclose(out);
  CHECK(pr_meas_read(q, &o, &m, &e) == 0);
  CHECK(m.run[0].cycle[0] == '\0' && m.nphase == 1 && !strcmp(m.phase[0].name, "run1"));
  pr_meas_free(&m);
  for (int i = 0; i < 3; i++) pr_cycle_free(&c[i]);
}

/* The spike rule: f > 3 g/s and f > 10 max(neighbours) + 1 g/s. */
static void spikes(void) {
  static const double fu[14] = {0.5, 0, 3.5, 0.2, 3.49, 0.25, 0, 2.9, 0, 0.2, 8, 0.3, 9, 9};
  char text[1024];
  int k = snprintf(text, sizeof text, "time[s],speed[mph],fuel[g/s]\n");
  for (int i = 0; i < 14; i++)
    k += snprintf(text + k, sizeof text - (size_t)k, "%d,20,%g\n", i, fu[i]);
  const char *p = write_text("spikes.csv", text);
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(p, NULL, &m, &e) == 0);
  /* i = 2: 3.5 > 10 x 0.2 + 1; i = 4: 3.49 < 10 x 0.25 + 1; i = 7: below 3 g/s; i = 10: 8 > 4;
   * i = 12: 9 < 91; i = 13: the last sample has one neighbour */
  CHECK(m.nspike == 2 && m.nspike_total == 2);
  if (m.nspike == 2) {
    CHECK(m.spike[0].i == 2 && m.spike[0].line == 4);
    CHECK_NEAR(m.spike[0].fuel_kg_s, 3.5e-3, 1e-15);
    CHECK(m.spike[1].i == 10 && m.spike[1].line == 12);
  }
  CHECK_NEAR(m.fuel[10], 8e-3, 1e-15); /* kept */
  pr_meas_free(&m);
  /* more spikes than spike[] holds: the first 64 stored, all counted */
  p = tmp_file("many_spikes.csv");
  FILE *f = fopen(p, "w");
  if (!f) abort();
  fprintf(f, "time[s],speed[mph],fuel[g/s]\n");
  for (int i = 0; i < 141; i++) fprintf(f, "%d,20,%d\n", i, i % 2 ? 5 : 0);
  fclose(f);
  CHECK(pr_meas_read(p, NULL, &m, &e) == 0);
  CHECK(m.nspike == PR_MEAS_MAX_SPIKE && m.nspike_total == 70);
  CHECK(m.spike[63].i == 127);
  pr_meas_free(&m);
}

/* The median sample interval of an irregular file. */
static void median_interval(void) {
  /* intervals 1, 2, 1, 2, 1, 2, 1, 2, 1: five of 1 s, four of 2 s */
  const char *p = write_text("irregular.csv", "time[s],speed[mph],fuel[g/s]\n0,5,1\n1,5,1\n"
                             "3,5,1\n4,5,1\n6,5,1\n7,5,1\n9,5,1\n10,5,1\n12,5,1\n13,5,1\n");
  pr_meas m;
  bd_err e = {0};
  CHECK(pr_meas_read(p, NULL, &m, &e) == 0);
  CHECK_NEAR(m.dt_s, 1, 0);
  pr_meas_free(&m);
  /* one more, 1.5 s: ten intervals, the mean of the middle two (1 and 1.5) */
  p = write_text("irregular2.csv", "time[s],speed[mph],fuel[g/s]\n0,5,1\n1,5,1\n3,5,1\n4,5,1\n"
                 "6,5,1\n7,5,1\n9,5,1\n10,5,1\n12,5,1\n13,5,1\n14.5,5,1\n");
  CHECK(pr_meas_read(p, NULL, &m, &e) == 0);
  CHECK_NEAR(m.dt_s, 1.25, 0);
  pr_meas_free(&m);
}

/* ---- errors: one case per class, each naming the file, the row and the column ------------- */

static void errors(void) {
  pr_meas_opts o = {0};
  const char *p;
  const char *H = "time[s],speed[mph],fuel[g/s],note";
  /* the reference file is fine */
  pr_meas m;
  bd_err e = {0};
  p = gen("ok.csv", NULL, 20, -1, NULL);
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.n == 20 && m.nrun == 1);
  pr_meas_free(&m);

  p = tmp_file("none.csv");
  expect_err(p, &o, p, ": cannot open data file", NULL);
  p = write_text("header_only.csv", "time[s],speed[mph],fuel[g/s]\n");
  expect_err(p, &o, p, ":1: CSV file has a header but no data rows", NULL);
  p = gen("ragged.csv", H, 20, 5, "5,10,1");
  expect_err(p, &o, p, ":7: ragged row: 3 fields, the header has 4 columns", NULL);
  p = gen("text.csv", H, 20, 5, "5,abc,1,x");
  expect_err(p, &o, p, ":7: column 2 (speed[mph]): not a number 'abc'", NULL);
  p = gen("empty_cell.csv", H, 20, 5, "5,,1,x");
  expect_err(p, &o, p, ":7: column 2 (speed[mph]): empty cell", NULL);
  p = gen("nan.csv", H, 20, 8, "8,10,nan,x");
  expect_err(p, &o, p, ":10: column 3 (fuel[g/s]): NaN or Inf 'nan'", NULL);
  p = gen("inf.csv", H, 20, 3, "inf,10,1,x");
  expect_err(p, &o, p, ":5: column 1 (time[s]): NaN or Inf 'inf'", NULL);
  /* of two bad cells, the earlier row */
  p = write_text("two_bad.csv", "time[s],speed[mph],fuel[g/s]\n0,1,1\n1,x,1\n2,1,y\n3,1,1\n");
  expect_err(p, &o, p, ":3: column 2 (speed[mph]): not a number 'x'", NULL);
  p = write_text("two_bad2.csv", "time[s],speed[mph],fuel[g/s]\n0,1,1\n1,1,y\n2,x,1\n3,1,1\n");
  expect_err(p, &o, p, ":3: column 3 (fuel[g/s]): not a number 'y'", NULL);

  p = gen("dup.csv", H, 20, 5, "4,10,1,x");
  expect_err(p, &o, p, ":7: column 1 (time[s]): duplicate time 4 s", NULL);
  p = gen("back.csv", H, 20, 5, "3,10,1,x");
  expect_err(p, &o, p, ":7: column 1 (time[s]): time goes backwards: 3 s after 4 s", NULL);
  p = gen("gap.csv", H, 20, 5, "11,10,1,x");
  expect_err(p, &o, p, ":7: column 1 (time[s]): gap of 7 s after t = 4 s", NULL);
  p = gen("neg_speed.csv", H, 20, 5, "5,-0.5,1,x");
  expect_err(p, &o, p, ":7: column 2 (speed[mph]): negative speed -0.5", NULL);
  p = gen("neg_fuel.csv", H, 20, 5, "5,10,-0.06,x");
  expect_err(p, &o, p, ":7: column 3 (fuel[g/s]): negative fuel flow -0.06", NULL);
  /* not errors: meter noise down to -0.05 g/s is clipped and counted; a speed above -1e-9 m/s
   * reads as 0 */
  p = gen("clip.csv", H, 20, 5, "5,-1e-10,-0.04,x");
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.nfuel_clipped == 1);
  CHECK_NEAR(m.fuel[5], 0, 0);
  CHECK_NEAR(m.v[5], 0, 0);
  pr_meas_free(&m);

  p = gen("ccps.csv", "time[s],speed[mph],fuel[ccps],note", 20, -1, NULL);
  expect_err(p, &o, p,
             ":1: column 3 (fuel[ccps]): volumetric fuel needs a density: give --density or "
             "--test-fuel NAME (its specific gravity in fuels.csv)",
             NULL);
  o.density_kg_m3 = 750; /* with one: 1 cm^3/s = 0.75 g/s */
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.fuel_volumetric && m.density_kg_m3 == 750);
  CHECK_NEAR(m.fuel[0], 0.75e-3, 1e-15);
  pr_meas_free(&m);
  o.density_kg_m3 = 0;
  p = gen("few.csv", H, 9, -1, NULL);
  expect_err(p, &o, p, ":10: only 9 samples (at least 10 needed)", NULL);

  /* columns: missing, no unit, wrong dimension (each channel) */
  p = gen("no_speed.csv", "time[s],roll[mph],fuel[g/s],note", 20, -1, NULL);
  expect_err(p, &o, p,
             ":1: no speed column: none of Dyno_Spd, speed, vehicle_speed, v (name one with "
             "--speed COLUMN; columns: time[s], roll[mph], fuel[g/s], note)",
             NULL);
  p = gen("no_fuel.csv", "time[s],speed[mph],ff[g/s],note", 20, -1, NULL);
  expect_err(p, &o, p, ":1: no fuel column: none of Eng_FuelFlow_Direct_DI, fuel, fuel_rate",
             "--fuel-column COLUMN", NULL);
  p = gen("no_time.csv", "secs,speed[mph],fuel[g/s],note", 20, -1, NULL);
  expect_err(p, &o, p, ":1: no time column: none of Time, time, t", NULL);
  p = gen("unitless.csv", "time[s],speed,fuel[g/s],note", 20, -1, NULL);
  expect_err(p, &o, p,
             ":1: column 2 (speed): no unit in the header; the speed column needs one, e.g. "
             "speed[mph]",
             NULL);
  p = gen("speed_dim.csv", "time[s],speed[N],fuel[g/s],note", 20, -1, NULL);
  expect_err(p, &o, p,
             ":1: column 2 (speed[N]): the speed column needs a unit of m/s (e.g. speed[mph]), "
             "not kg*m/s^2",
             NULL);
  p = gen("time_dim.csv", "time[m],speed[mph],fuel[g/s],note", 20, -1, NULL);
  expect_err(p, &o, p, ":1: column 1 (time[m]): the time column needs a unit of s", NULL);
  p = gen("fuel_dim.csv", "time[s],speed[mph],fuel[kW],note", 20, -1, NULL);
  expect_err(p, &o, p,
             ":1: column 3 (fuel[kW]): the fuel column must be a mass flow (kg/s, e.g. g/s) "
             "or a volume flow (m^3/s, e.g. ccps), not kg*m^2/s^3",
             NULL);
  p = gen("weng_dim.csv", "time[s],speed[mph],fuel[g/s],Eng_Spd[Nm]", 20, -1, NULL);
  expect_err(p, &o, p, ":1: column 4 (Eng_Spd[Nm]): the engine speed column needs a unit of 1/s",
             NULL);
  p = gen("trq_dim.csv", "time[s],speed[mph],fuel[g/s],Eng_Trq[rpm]", 20, -1, NULL);
  expect_err(p, &o, p, ":1: column 4 (Eng_Trq[rpm]): the torque column needs a unit of", NULL);
  p = gen("cur_dim.csv", "time[s],speed[mph],fuel[g/s],Batt_Curr[V]", 20, -1, NULL);
  expect_err(p, &o, p, ":1: column 4 (Batt_Curr[V]): the battery current column needs a unit "
             "of A", NULL);
  p = gen("gear_dim.csv", "time[s],speed[mph],fuel[g/s],Gear[rpm]", 20, -1, NULL);
  expect_err(p, &o, p, ":1: column 4 (Gear[rpm]): the gear column is a number without "
             "dimension, not 1/s", NULL);

  /* runs */
  p = write_text("off.csv", "time[s],speed[mph],fuel[g/s]\n");
  {
    FILE *f = fopen(p, "a");
    for (int i = 0; i < 200; i++) fprintf(f, "%d,0,0.01\n", i);
    fclose(f);
  }
  expect_err(p, &o, p, ":2: no run: the engine is off throughout", NULL);
  p = write_text("many_runs.csv", "time[s],speed[mph],fuel[g/s]\n");
  {
    FILE *f = fopen(p, "a");
    for (int i = 0; i < 17 * 6; i++) fprintf(f, "%d,%d,%d\n", i, i % 6 < 2 ? 5 : 0, i % 6 < 2);
    fclose(f);
  }
  o.soak_min_s = 3;
  expect_err(p, &o, p, ":98: more than 16 runs (engine-off soaks of at least 3 s split the file)",
             NULL); /* the 17th run starts at t = 96 s, file line 98 */
  o.soak_min_s = 0;

  /* a reference cycle that cannot be read */
  const char *bad_refs[] = {refs[0], "/nonexistent/cycle.csv", NULL};
  o.ref_cycles = bad_refs;
  p = gen("ok2.csv", NULL, 20, -1, NULL);
  expect_err(p, &o, "/nonexistent/cycle.csv: cannot open data file", NULL);
  o.ref_cycles = NULL;
}

/* --phases: syntax and placement, each naming the offending item. */
static void phase_errors(void) {
  const char *p = tmp_paths[0]; /* generic.csv: runs 0-99 s and 250-399 s */
  pr_meas_opts o = {0};
  pr_meas m;
  bd_err e = {0};
  o.phases = "a:0-50,b:50-99,c:250.5-399";
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.nphase == 3);
  check_phase(&m, "b", 0, 50, 99);
  check_phase(&m, "c", 1, 250.5, 399);
  pr_meas_free(&m);
  /* 33 phases of 1 s */
  char many[512];
  int k = 0;
  for (int i = 0; i < 33; i++)
    k += snprintf(many + k, sizeof many - (size_t)k, "%sp%d:%d-%d", i ? "," : "", i, i, i + 1);
  o.phases = many;
  expect_err(p, &o, p, ": more than 32 phases", NULL);
  o.phases = many + 1 + strlen("p0:0-1"); /* 32 are fine */
  CHECK(pr_meas_read(p, &o, &m, &e) == 0);
  CHECK(m.nphase == 32);
  pr_meas_free(&m);
  static const struct {
    const char *phases, *msg;
  } bad[] = {
      {"a", "--phases item 1 'a': expected NAME:T0-T1 (no ':')"},
      {"a:0-50,b:60", "--phases item 2 'b:60': expected T0-T1 after the name"},
      {"a:0-x", "--phases item 1 'a:0-x': expected T0-T1"},
      {"a:0-50x", "--phases item 1 'a:0-50x': expected T0-T1"},
      {":0-50", "--phases item 1 ':0-50': empty name"},
      {"a+b:0-50", "--phases item 1 'a+b:0-50': name character '+' is not one of"},
      {"abcdefghijklmnopqrstuvwxyz:0-50", "name longer than 23 characters"},
      {"a:50-50", "--phases item 1 'a:50-50': T0 must be less than T1"},
      {"a:60-50", "T0 must be less than T1"},
      {"a:nan-50", "times must be finite"},
      {"a:-10-50", "--phases item 1 'a:-10-50': outside the data (t = 0 to 399 s)"},
      {"a:300-400", "outside the data"},
      {"a:90-260", "--phases item 1 'a:90-260': not inside one run (runs: 0-99 s, 250-399 s)"},
      {"a:0-50,b:40-60", "--phases item 2 'b:40-60': overlaps item 1 (a:0-50)"},
      {"a:0-50,a:60-70", "--phases item 2 'a:60-70': duplicate name (item 1)"},
      {"a:0-50,", "--phases item 2 '': empty item"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    o.phases = bad[i].phases;
    char where[160];
    snprintf(where, sizeof where, "%s: --phases item", p);
    expect_err(p, &o, where, bad[i].msg, NULL);
  }
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_meas_XXXXXX");
  if (!mkdtemp(tmpdir)) return 99;
  init_refs();
  generic(); /* first: phase_errors reads its file */
  phase_errors();
  d3_cold_ftp();
  d3_warm_udds();
  d3_no_refs();
  d3_user_phases();
  named_columns();
  synthetic_cycles();
  spikes();
  median_interval();
  errors();
  for (int i = 0; i < ntmp; i++) unlink(tmp_paths[i]);
  rmdir(tmpdir);
  return tl_done("test_meas");
}
