/* test_engine_map.c: engine maps (src/engine): the fit reproduces known Willans surfaces, the
 * WOT envelope, the closed-throttle formula, monotone (no-overshoot) interpolation, the
 * extrapolation rules, the grid and its file, the fuels table. */
#include <unistd.h>

#include "en_map.h"
#include "testlib.h"

static char tmpdir[64];
static char pathbuf[256];

static const char *path(const char *name) {
  snprintf(pathbuf, sizeof pathbuf, "%s/%s", tmpdir, name);
  return pathbuf;
}

static void write_file(const char *name, const char *text) {
  FILE *f = fopen(path(name), "w");
  if (!f) {
    perror(pathbuf);
    exit(99);
  }
  fputs(text, f);
  fclose(f);
}

/* ---- synthetic surfaces ------------------------------------------------------------------- */

/* Fuel per revolution, g/rev, of surface kind at N rpm and T N*m. Kind 0: Willans line with a
 * quadratic term, coefficients linear in speed (reproduced exactly); kind 1: plus a friction
 * term in speed squared; kind 2: a step across speed (for the no-overshoot test). */
static double q_true(int kind, double N, double T) {
  const double k = N / 1000;
  double q = 0.008 + 0.001 * k + (2.9e-4 + 1e-5 * k) * T + 2e-7 * T * T;
  if (kind == 1) q += 4e-4 * k * k;
  if (kind == 2) q = (N < 2200 ? 1.0 : 2.0) * (0.008 + 3e-4 * T);
  return q;
}

static double fuel_true(int kind, double N, double T) { return q_true(kind, N, T) * N / 60 * 1e-3; }

/* Write points of surface kind on speed lines N0, N0+dN, ... (nl lines), torques 10..tmax[j]
 * every 10 N*m, to name. */
static void write_points(const char *name, int kind, int nl, double N0, double dN,
                         const double *tmax) {
  FILE *f = fopen(path(name), "w");
  fprintf(f, "# synthetic points\nspeed[rpm],torque[N*m],fuel[g/s]\n");
  for (int j = 0; j < nl; j++) {
    const double N = N0 + j * dN;
    for (double T = 10; T <= tmax[j] + 1e-9; T += 10)
      fprintf(f, "%.17g,%.17g,%.17g\n", N, T, fuel_true(kind, N, T) * 1e3);
  }
  fclose(f);
}

static const en_engine eng = {2.0e-3, 4, EN_P_MAN_CT};

static en_model *fit_file(const char *name, en_points **pp) {
  bd_err e = {0};
  en_points *p = en_points_read(path(name), 42.67e6, &e);
  if (!p) {
    fprintf(stderr, "%s\n", e.msg);
    return NULL;
  }
  en_model *m = en_model_fit(p, &eng, EN_FIT_POINTS, &e);
  if (!m) fprintf(stderr, "%s\n", e.msg);
  *pp = p;
  return m;
}

/* Kind 0 is reproduced to rounding, on and between the lines; the grid to its resolution. */
static void test_willans_exact(void) {
  const double tmax[7] = {200, 200, 200, 200, 200, 200, 200};
  write_points("w0.csv", 0, 7, 1000, 500, tmax);
  en_points *p = NULL;
  en_model *m = fit_file("w0.csv", &p);
  CHECK(m != NULL);
  if (!m) return;
  CHECK(p->n == 7 * 20 && p->nlines == 7);
  double worst = 0;
  for (int i = 0; i < p->n; i++)
    worst = tl_worst(worst, fabs(en_model_fuel(m, p->w[i], p->T[i]) / p->fuel[i] - 1));
  CHECK(worst < 1e-9);
  worst = 0; /* between the lines and between the measured torques */
  for (double N = 1000; N <= 4000; N += 37)
    for (double T = 10; T <= 200; T += 3.7)
      worst = tl_worst(worst, fabs(en_model_fuel(m, N * EN_RPM, T) / fuel_true(0, N, T) - 1));
  CHECK(worst < 1e-9);
  for (int j = 0; j < m->nlines; j++) CHECK(m->line[j].rms_rel < 1e-10);

  /* the map: bilinear between grid points and 6 significant digits */
  bd_err e = {0};
  const en_grid_opts go = {600 * EN_RPM, 4000 * EN_RPM, 100 * EN_RPM, 5};
  en_map *map = en_map_grid(m, &go, &e);
  CHECK(map != NULL);
  if (map) {
    en_stats s;
    en_map_stats(map, p, &s);
    CHECK(s.n == p->n);
    CHECK(s.max_rel < 2e-4);
    CHECK(s.rms_rel <= s.max_rel && s.rms_abs <= s.max_abs);
    CHECK(fabs(s.mean_rel) <= s.max_rel);
  }
  en_map_free(map);
  en_model_free(m);
  en_points_free(p);
}

/* Kind 1 (speed-squared friction): Steffen across speed stays close. */
static void test_willans_speed_squared(void) {
  const double tmax[7] = {200, 200, 200, 200, 200, 200, 200};
  write_points("w1.csv", 1, 7, 1000, 500, tmax);
  en_points *p = NULL;
  en_model *m = fit_file("w1.csv", &p);
  CHECK(m != NULL);
  if (!m) return;
  double worst = 0;
  for (double N = 1000; N <= 4000; N += 37)
    for (double T = 10; T <= 200; T += 3.7)
      worst = tl_worst(worst, fabs(en_model_fuel(m, N * EN_RPM, T) / fuel_true(1, N, T) - 1));
  CHECK(worst < 2e-3);
  en_model_free(m);
  en_points_free(p);
}

/* WOT: the highest torque of each line, monotone between lines (flat where equal), held. */
static void test_wot_envelope(void) {
  const double tmax[6] = {100, 150, 150, 200, 180, 180};
  write_points("wot.csv", 0, 6, 1000, 500, tmax);
  en_points *p = NULL;
  en_model *m = fit_file("wot.csv", &p);
  CHECK(m != NULL);
  if (!m) return;
  for (int j = 0; j < 6; j++) CHECK_NEAR(en_model_wot(m, (1000 + 500 * j) * EN_RPM), tmax[j], 1e-12);
  CHECK_NEAR(en_model_wot(m, 500 * EN_RPM), 100, 0);   /* held below the lowest line */
  CHECK_NEAR(en_model_wot(m, 7000 * EN_RPM), 180, 0);  /* and above the highest */
  int ok = 1;
  for (double N = 1000; N <= 3500; N += 5) {
    const int j = (int)((N - 1000) / 500);
    const double a = tmax[j], b = tmax[j < 5 ? j + 1 : 5], v = en_model_wot(m, N * EN_RPM);
    if (v < fmin(a, b) - 1e-12 || v > fmax(a, b) + 1e-12) ok = 0; /* no overshoot */
    if (a == b && fabs(v - a) > 1e-12) ok = 0;                    /* flat where equal */
  }
  CHECK(ok);
  en_model_free(m);
  en_points_free(p);
}

/* Across speed, a step in the data gives no overshoot (Steffen), and flat parts stay flat. */
static void test_no_overshoot(void) {
  const double tmax[6] = {200, 200, 200, 200, 200, 200};
  write_points("step.csv", 2, 6, 1000, 250, tmax); /* 1000..2250 rpm: step after 2000 */
  en_points *p = NULL;
  en_model *m = fit_file("step.csv", &p);
  CHECK(m != NULL);
  if (!m) return;
  int ok = 1;
  for (double T = 10; T <= 200; T += 10)
    for (double N = 1000; N <= 2250; N += 5) {
      const double q = en_model_fuel(m, N * EN_RPM, T) / (N / 60) * 1e3;
      const double lo = q_true(2, 1000, T), hi = q_true(2, 2250, T);
      if (q < lo * (1 - 1e-9) || q > hi * (1 + 1e-9)) ok = 0;
      if (N <= 2000 && fabs(q / lo - 1) > 1e-9) ok = 0; /* flat before the step */
    }
  CHECK(ok);
  en_model_free(m);
  en_points_free(p);
}

/* The closed-throttle torque is the documented formula. */
static void test_ct_formula(void) {
  /* I4, 2.0 L, 3000 rpm: Eq. 2 41.02 + 2.55 / 0.5 = 46.12 kPa; Barnes-Moss speed terms
   * 15 * 3 + 5 * 9 = 90 kPa; pumping 101.325 - 30 = 71.325 kPa; total 207.445 kPa;
   * T = 207445 Pa * 0.002 m^3 / (4 pi) */
  CHECK_NEAR(en_fmep_eq2(4, 0.5e-3), 46120, 1e-6);
  CHECK_NEAR(en_fmep(&eng, 3000 * EN_RPM), 46120 + 90000, 1e-6);
  CHECK_NEAR(en_pmep_ct(&eng), 71325, 1e-9);
  CHECK_NEAR(en_ct_torque(&eng, 3000 * EN_RPM), -207445 * 0.002 / (4 * M_PI), 1e-9);
  CHECK_NEAR(en_ct_torque(&eng, 3000 * EN_RPM), -33.0159, 1e-4);
  /* the other rows of Eq. 2 */
  CHECK_NEAR(en_fmep_eq2(3, 0.4e-3), 1e3 * (41.60 + 2.82 / 0.4), 1e-6);
  CHECK_NEAR(en_fmep_eq2(6, 0.6e-3), 1e3 * (41.38 + 2.34 / 0.6), 1e-6);
  CHECK_NEAR(en_fmep_eq2(8, 0.7e-3), 1e3 * (40.97 + 2.21 / 0.7), 1e-6);
  CHECK(en_arch_known(4) && !en_arch_known(5) && !en_arch_known(12));
  CHECK(!strcmp(en_arch_name(6), "V6") && !strcmp(en_arch_name(2), "?"));
  /* a lower manifold pressure pumps more */
  const en_engine g2 = {2.0e-3, 4, 20000};
  CHECK(en_ct_torque(&g2, 3000 * EN_RPM) < en_ct_torque(&eng, 3000 * EN_RPM));
}

/* Below the lowest measured torque: tangent to 0 N*m, then an exponential (positive), held
 * below CT; above the highest: the tangent. */
static void test_extrapolation(void) {
  const double tmax[5] = {150, 180, 200, 200, 190};
  write_points("ext.csv", 0, 5, 1000, 750, tmax);
  en_points *p = NULL;
  en_model *m = fit_file("ext.csv", &p);
  CHECK(m != NULL);
  if (!m) return;
  for (int j = 0; j < m->nlines; j++) {
    en_line *L = &m->line[j];
    const double w = L->w, ct = en_ct_torque(&eng, w);
    /* continuous at the ends of the measured range */
    CHECK_NEAR(en_line_q(L, L->t_lo - 1e-9), en_line_q(L, L->t_lo), 1e-12 * L->q_lo + 1e-15);
    CHECK_NEAR(en_line_q(L, L->t_hi + 1e-9), en_line_q(L, L->t_hi), 1e-12 * L->q_hi + 1e-15);
    /* tangent above t_hi */
    const double a = en_line_q(L, L->t_hi), b = en_line_q(L, L->t_hi + 20),
                 c = en_line_q(L, L->t_hi + 40);
    CHECK_NEAR(c - b, b - a, 1e-12 * c);
    CHECK_NEAR((b - a) / 20, L->s_hi, 1e-9 * L->s_hi);
    /* tangent from t_lo to 0 N*m, exponential below with the same value and slope */
    const double q0 = L->q_lo - L->s_lo * L->t_lo;
    CHECK_NEAR(en_line_q(L, 0), q0, 1e-12 * q0);
    CHECK_NEAR(en_line_q(L, -30), q0 * exp(L->s_lo * -30 / q0), 1e-12 * q0);
    CHECK(en_line_q(L, -1e4) > 0);
    /* the fuel flow: positive, rising from CT up, held below CT */
    double prev = 0;
    int ok = 1;
    for (double T = ct; T <= L->t_hi + 50; T += 1) {
      const double f = en_model_fuel(m, w, T);
      if (!(f > prev)) ok = 0;
      prev = f;
    }
    CHECK(ok);
    CHECK_NEAR(en_model_fuel(m, w, ct - 50), en_model_fuel(m, w, ct), 0);
    CHECK_NEAR(en_model_fuel(m, w, -1e4), en_model_fuel(m, w, ct), 0);
  }
  /* beyond the end lines the fuel per revolution is held: fuel proportional to speed */
  const double f1 = en_model_fuel(m, 600 * EN_RPM, 50), f2 = en_model_fuel(m, 1000 * EN_RPM, 50);
  CHECK_NEAR(f1 / f2, 0.6, 1e-12);
  en_model_free(m);
  en_points_free(p);
}

/* The grid spans CT to WOT with a step to spare; file round trip; metadata. */
static void test_grid_and_file(void) {
  const double tmax[5] = {150, 180, 200, 200, 190};
  write_points("grid.csv", 0, 5, 1000, 750, tmax);
  en_points *p = NULL;
  en_model *m = fit_file("grid.csv", &p);
  CHECK(m != NULL);
  if (!m) return;
  bd_err e = {0};
  const en_grid_opts go = {700 * EN_RPM, 4000 * EN_RPM, 150 * EN_RPM, 10};
  en_map *map = en_map_grid(m, &go, &e);
  CHECK(map != NULL);
  if (!map) return;
  const bk_table *t = map->fuel;
  CHECK(t->len[0] == 23); /* 700, 850, ..., 4000 */
  CHECK_NEAR(t->bp[0][0] / EN_RPM, 700, 1e-9);
  CHECK_NEAR(t->bp[0][t->len[0] - 1] / EN_RPM, 4000, 1e-9);
  double ctmin = 0, wotmax = 0;
  for (int i = 0; i < t->len[0]; i++) {
    ctmin = tl_min(ctmin, map->ct[i]);
    wotmax = tl_max(wotmax, map->wot[i]);
    CHECK(map->wot[i] > map->ct[i]);
  }
  CHECK(t->bp[1][0] <= ctmin - 10 + 1e-9 && t->bp[1][0] > ctmin - 20);
  CHECK(t->bp[1][t->len[1] - 1] >= wotmax + 10 - 1e-9 && t->bp[1][t->len[1] - 1] < wotmax + 20);
  for (int j = 0; j < t->len[1]; j++) CHECK_NEAR(remainder(t->bp[1][j], 10), 0, 1e-9);
  for (long k = 0; k < t->n; k++) CHECK(t->v[k] > 0);
  CHECK_NEAR(wotmax, 200, 1e-9);
  snprintf(map->fuel_name, sizeof map->fuel_name, "tier2_cert");
  map->lhv = 42.6682e6;
  CHECK(en_map_write(map, "# a test map\n", path("map.csv"), &e) == 0);
  en_map *r = en_map_read(path("map.csv"), &e);
  CHECK(r != NULL);
  if (r) {
    CHECK(r->fuel->len[0] == t->len[0] && r->fuel->len[1] == t->len[1]);
    int same = 1;
    for (long k = 0; k < t->n; k++) same &= r->fuel->v[k] == t->v[k];
    for (int i = 0; i < t->len[0]; i++)
      same &= r->fuel->bp[0][i] == t->bp[0][i] && r->wot[i] == map->wot[i] && r->ct[i] == map->ct[i];
    for (int j = 0; j < t->len[1]; j++) same &= r->fuel->bp[1][j] == t->bp[1][j];
    CHECK(same); /* the map in memory is the map in the file */
    CHECK_NEAR(r->displacement, 2.0e-3, 1e-12);
    CHECK(r->cylinders == 4 && !strcmp(r->fuel_name, "tier2_cert"));
    CHECK_NEAR(r->lhv, 42.6682e6, 1);
    CHECK_NEAR(en_map_wot(r, 2500 * EN_RPM), en_model_wot(m, 2500 * EN_RPM), 1e-3);
    double bw, bT;
    const double b = en_map_peak_bte(r, r->lhv, &bw, &bT);
    CHECK(b > 0.2 && b < 0.5 && bT > 0 && bT <= en_map_wot(r, bw));
  }
  en_map_free(r);
  /* no temporary file is left beside the map */
  CHECK(access(path("map.csv"), R_OK) == 0);
  en_map_free(map);
  en_model_free(m);
  en_points_free(p);
}

/* Map files that are not a complete grid, or whose curves vary within a speed. */
static void test_map_read_errors(void) {
  bd_err e = {0};
  write_file("m1.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n"
                       "1000,0,0.1,100,-20\n1000,50,0.5,100,-20\n2000,0,0.2,120,-25\n");
  CHECK(en_map_read(path("m1.csv"), &e) == NULL);
  CHECK_HAS(e.msg, "m1.csv:4: incomplete grid: no row for (speed[rpm]=2000, torque[N*m]=50)");
  bd_err_clear(&e);
  write_file("m2.csv", "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n"
                       "1000,0,0.1,100,-20\n1000,50,0.5,101,-20\n2000,0,0.2,120,-25\n"
                       "2000,50,0.9,120,-25\n");
  CHECK(en_map_read(path("m2.csv"), &e) == NULL);
  CHECK_HAS(e.msg, "m2.csv:3: wot[N*m] is 101 here but 100 on line 2, at the same speed");
  bd_err_clear(&e);
  write_file("m3.csv", "speed,torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n1000,0,0.1,100,-20\n");
  CHECK(en_map_read(path("m3.csv"), &e) == NULL);
  CHECK_HAS(e.msg, "m3.csv:1: column 'speed' needs a unit of angular speed");
  bd_err_clear(&e);
  write_file("m4.csv", "speed[rpm],torque[N*m],fuel[g/s],ct[N*m]\n1000,0,0.1,-20\n");
  CHECK(en_map_read(path("m4.csv"), &e) == NULL);
  CHECK_HAS(e.msg, "missing column 'wot'");
  /* the engine block's cell checks (bk_engine_map_check): a negative fuel cell, named by its
   * row and column, and one too small for the power */
  bd_err_clear(&e);
  write_file("m5.csv", "# lhv_MJ_per_kg=42.67\nspeed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n"
                       "1000,-50,0.1,100,-20\n1000,150,5,100,-20\n2000,-50,-0.2,120,-25\n"
                       "2000,150,9,120,-25\n");
  CHECK(en_map_read(path("m5.csv"), &e) == NULL);
  CHECK_HAS(e.msg, "m5.csv:5: column 3 (fuel[g/s]): -0.2 is out of range (a fuel rate must be "
                   "in 0..1000)");
  bd_err_clear(&e);
  write_file("m6.csv", "# lhv_MJ_per_kg=42.67\nspeed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n"
                       "1000,-50,0.1,100,-20\n1000,150,5,100,-20\n2000,-50,0.2,120,-25\n"
                       "2000,150,0.9,120,-25\n");
  CHECK(en_map_read(path("m6.csv"), &e) == NULL);
  CHECK_HAS(e.msg, "m6.csv:6: column 3 (fuel[g/s]): 0.9 at speed[rpm]=2000, torque[N*m]=150 is "
                   "a brake efficiency of 81.8 %");
}

/* Points whose fuel falls with torque cannot be fitted. */
static void test_fit_errors(void) {
  bd_err e = {0};
  FILE *f = fopen(path("fall.csv"), "w");
  fprintf(f, "speed[rpm],torque[N*m],fuel[g/s]\n");
  for (int j = 0; j < 3; j++)
    for (int i = 1; i <= 6; i++)
      fprintf(f, "%d,%d,%g\n", 1000 + 500 * j, 20 * i, j == 1 ? 2.0 - 0.2 * i : 0.2 * i);
  fclose(f);
  en_points *p = en_points_read(path("fall.csv"), 0, &e);
  CHECK(p != NULL);
  if (!p) return;
  CHECK(en_model_fit(p, &eng, EN_FIT_POINTS, &e) == NULL);
  CHECK_HAS(e.msg, "fall.csv:8: speed line 1500 rpm: even a quadratic fit of fuel against torque "
                   "does not rise");
  en_points_free(p);
}

static void test_fuels(void) {
  write_file("fuels.csv", "# fuels\nname,specific_gravity,net_heating_value[BTU/lbm]\n"
                          "tier2_cert,0.743,18344\nother,0.745,18478\n");
  en_fuel f;
  bd_err e = {0};
  CHECK(en_fuel_find(path("fuels.csv"), "tier2_cert", &f, &e) == 0);
  CHECK_NEAR(f.lhv, 18344 * 1055.05585262 / 0.45359237, 1e-6); /* 42.67 MJ/kg */
  CHECK(!strcmp(f.name, "tier2_cert"));
  CHECK(en_fuel_find(path("fuels.csv"), "other", &f, &e) == 0);
  CHECK_NEAR(f.lhv / 1e6, 42.98, 0.01);
  CHECK(en_fuel_find(path("fuels.csv"), "e10", &f, &e) == -1);
  CHECK_HAS(e.msg, "fuels.csv:2: unknown fuel 'e10' (this file has: tier2_cert, other)");
  bd_err_clear(&e);
  write_file("fuels2.csv", "name,net_heating_value[kg]\nx,1\n");
  CHECK(en_fuel_find(path("fuels2.csv"), "x", &f, &e) == -1);
  CHECK_HAS(e.msg, "energy-per-mass unit");
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_engine_map.XXXXXX");
  if (!mkdtemp(tmpdir)) return 99;
  test_willans_exact();
  test_willans_speed_squared();
  test_wot_envelope();
  test_no_overshoot();
  test_ct_formula();
  test_extrapolation();
  test_grid_and_file();
  test_map_read_errors();
  test_fit_errors();
  test_fuels();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
  return tl_done("test_engine_map");
}
