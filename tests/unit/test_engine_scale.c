/* test_engine_scale.c: engine scaling (src/engine/en_scale.c): Eq. 1 and Eq. 2 against hand
 * calculations, the identity, proportional resizing (also against the engine block's own),
 * each adjustment alone, knock only when upsizing, the file read back, the errors, en_diff. */
#include <unistd.h>

#include "en_scale.h"
#include "powertrain/engine_map.h"
#include "testlib.h"

#define TOL 1.2e-5 /* relative: two roundings to the 6 digits of a map file */

static char tmpdir[64];
static char pathbuf[256];

static const char *path(const char *name) {
  snprintf(pathbuf, sizeof pathbuf, "%s/%s", tmpdir, name);
  return pathbuf;
}

/* The synthetic engine: CT(N) = -(20 + 3 N/1000) N*m, WOT 200 N*m; fuel per revolution
 * q = 0.01 + 3e-4 tau + c tau^2 g/rev with tau = T - CT (indicated torque), held below CT. */
static double ct_of(double N) { return -(20 + 3 * N / 1000); }
static double q_of(double c, double tau) { return 0.01 + 3e-4 * tau + c * tau * tau; }
/* fuel flow, g/s */
static double fuel_of(double c, double N, double T) {
  const double tau = fmax(T - ct_of(N), 0);
  return q_of(c, tau) * N / 60;
}

/* Write the synthetic map (speeds 1000..5000 every 500 rpm, torques -60..250 every 5 N*m) with
 * the given metadata line (NULL: none). */
static void write_map(const char *name, double c, const char *meta, double N0) {
  FILE *f = fopen(path(name), "w");
  if (!f) exit(99);
  fprintf(f, "# synthetic engine map\n");
  if (meta) fprintf(f, "%s\n", meta);
  fprintf(f, "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]\n");
  for (double N = N0; N <= 5000 + 1e-9; N += 500)
    for (double T = -60; T <= 250 + 1e-9; T += 5)
      fprintf(f, "%.17g,%.17g,%.6g,200,%.17g\n", N, T, fuel_of(c, N, T), ct_of(N));
  fclose(f);
}

static const char *META = "# displacement_L=2.0 cylinders=4 fuel=tier2_cert lhv_MJ_per_kg=42.6681";

static en_map *read_map(const char *name) {
  bd_err e = {0};
  en_map *m = en_map_read(path(name), &e);
  if (!m) fprintf(stderr, "%s\n", e.msg);
  return m;
}

static en_map *scale(const en_map *m, double disp_L, int cyl, unsigned steps, en_scale_info *in) {
  bd_err e = {0};
  const en_scale_opts o = {disp_L * 1e-3, cyl, steps, 0};
  en_map *r = en_map_scale(m, "src.csv", &o, in, &e);
  if (!r) fprintf(stderr, "%s\n", e.msg);
  return r;
}

/* the fuel of grid point (i, j), kg/s */
static double cell(const en_map *m, int i, int j) { return m->fuel->v[(long)i * m->fuel->len[1] + j]; }

static void test_equations(void) {
  /* Eq. 1: x = 1 is no change; at 1250 rpm the factor is x^(-1/11.5); at 2500 rpm half the
   * change. x = 1.25 (2.0 to 2.5 L, the paper's example): 1.25^(-1/11.5) = exp(-ln 1.25 /
   * 11.5) = exp(-0.0194040) = 0.980783 */
  CHECK(en_ht_factor(1.0, 700 * EN_RPM) == 1.0);
  CHECK_NEAR(en_ht_factor(1.25, 1250 * EN_RPM), 0.980783, 1e-6);
  CHECK_NEAR(en_ht_factor(1.25, 2500 * EN_RPM), 0.990392, 1e-6);
  CHECK_NEAR(en_ht_factor(0.8, 1250 * EN_RPM), 1.019593, 1e-6); /* 0.8^(-1/11.5) */
  /* Eq. 2: I4 2.0 L -> 2.5 L: FMEP 41.02 + 2.55/0.5 = 46.12 kPa -> 41.02 + 2.55/0.625 = 45.10
   * kPa; brake torque +1.02 kPa * 2.5 L / (4 pi) = +0.202923 N*m */
  CHECK_NEAR(en_fric_dtorque(4, 2.0e-3, 4, 2.5e-3), 1020 * 2.5e-3 / (4 * M_PI), 1e-9);
  CHECK_NEAR(en_fric_dtorque(4, 2.0e-3, 4, 2.5e-3), 0.202923, 1e-6);
  /* I4 1.5 L -> I3 1.5 L: 41.02 + 2.55/0.375 = 47.82 -> 41.60 + 2.82/0.5 = 47.24 kPa */
  CHECK_NEAR(en_fric_dtorque(4, 1.5e-3, 3, 1.5e-3), 580 * 1.5e-3 / (4 * M_PI), 1e-9);
  /* V6 3.5 L -> I4 2.0 L: 41.38 + 2.34/0.58333 = 45.3914 -> 46.12 kPa: more friction */
  CHECK_NEAR(en_fric_dtorque(6, 3.5e-3, 4, 2.0e-3), -(46.12 - (41.38 + 2.34 * 6 / 3.5)) * 1e3 *
             2.0e-3 / (4 * M_PI), 1e-9);
  CHECK(en_fric_dtorque(4, 2.0e-3, 4, 2.0e-3) == 0);
}

static void test_identity(void) {
  write_map("quad.csv", 4e-7, META, 1000);
  en_map *m = read_map("quad.csv");
  CHECK(m != NULL);
  if (!m) return;
  en_scale_info in;
  en_map *r = scale(m, 2.0, 4, EN_SCALE_ALL, &in);
  CHECK(r != NULL);
  if (r) {
    CHECK(in.k == 1 && in.x == 1 && in.dT_fric == 0 && in.ht_lo == 1 && in.ht_hi == 1);
    CHECK(!in.knock_done && in.knock_why != NULL);
    CHECK(r->fuel->len[0] == m->fuel->len[0] && r->fuel->len[1] == m->fuel->len[1]);
    int same = r->fuel->n == m->fuel->n;
    for (long k = 0; same && k < m->fuel->n; k++) same &= r->fuel->v[k] == m->fuel->v[k];
    for (int i = 0; same && i < m->fuel->len[0]; i++)
      same &= r->wot[i] == m->wot[i] && r->ct[i] == m->ct[i] &&
              r->fuel->bp[0][i] == m->fuel->bp[0][i];
    for (int j = 0; same && j < m->fuel->len[1]; j++) same &= r->fuel->bp[1][j] == m->fuel->bp[1][j];
    CHECK(same); /* scaling to the same engine is the identity, cell by cell */
    CHECK(r->cylinders == 4 && r->displacement == m->displacement && r->lhv == m->lhv);
  }
  en_map_free(r);
  en_map_free(m);
}

/* proportional resizing and each adjustment alone, on a map linear in torque above CT (which
 * Steffen's spline reproduces exactly) */
static void test_steps(void) {
  write_map("lin.csv", 0, META, 1000);
  en_map *m = read_map("lin.csv");
  CHECK(m != NULL);
  if (!m) return;
  const double k = 1.25;
  en_scale_info ip, ih, iff;
  en_map *p = scale(m, 2.5, 4, 0, &ip), *h = scale(m, 2.5, 4, EN_SCALE_HEAT, &ih);
  en_map *fr = scale(m, 2.5, 4, EN_SCALE_FRICTION, &iff);
  CHECK(p && h && fr);
  if (!p || !h || !fr) goto out;
  CHECK_NEAR(ip.k, k, 1e-12);
  CHECK_NEAR(ip.x, k, 1e-12);
  CHECK(ip.dT_fric == 0 && !ip.knock_done);
  /* the engine block's own proportional resizing of the same file */
  bd_err e = {0};
  bk_engine_map *b = bk_engine_map_read(path("lin.csv"), BK_MAP_ENVELOPE, 0, &e);
  CHECK(b != NULL && bk_engine_map_scale(b, k) == 0);
  const bk_table *t = p->fuel;
  int n = 0;
  for (int i = 0; i < t->len[0]; i++) {
    const double w = t->bp[0][i], N = w / EN_RPM;
    CHECK_NEAR(p->wot[i], k * 200, 1e-9);
    CHECK_NEAR(p->ct[i], k * ct_of(N), 1e-4);
    CHECK_NEAR(fr->wot[i] - p->wot[i], iff.dT_fric, 1e-4);
    CHECK_NEAR(fr->ct[i] - p->ct[i], iff.dT_fric, 1e-4);
    const double ht = en_ht_factor(k, w);
    for (int j = 0; j < t->len[1]; j++) {
      const double T = t->bp[1][j];
      if (T / k < ct_of(N) + 15) continue; /* the kink at CT: not linear there */
      n++;
      /* proportional: torques and fuel x k: the same BSFC at the same BMEP */
      const double want = k * fuel_of(0, N, T / k) * 1e-3;
      CHECK_NEAR(cell(p, i, j) / want, 1, TOL);
      if (b) {
        const double x[2] = {w, T};
        CHECK_NEAR(bk_table_eval(b->fuel, x, BK_METHOD_LINEAR, BK_EXTRAP_HOLD, NULL) / want, 1, TOL);
      }
      /* heat transfer: Eq. 1 times the proportional fuel */
      CHECK_NEAR(cell(h, i, j) / cell(p, i, j), ht, TOL);
    }
    for (int j = 0; j < fr->fuel->len[1]; j++) {
      const double T = fr->fuel->bp[1][j];
      if ((T - iff.dT_fric) / k < ct_of(N) + 15) continue;
      /* friction: the torque axis shifted by dT at the same fuel */
      CHECK_NEAR(cell(fr, i, j) / (k * fuel_of(0, N, (T - iff.dT_fric) / k) * 1e-3), 1, TOL);
    }
  }
  CHECK(n > 200);
  CHECK_NEAR(iff.dT_fric, 0.202923, 1e-6); /* as test_equations: 2.0 -> 2.5 L I4 */
  CHECK(ih.ht_lo < 1 && ih.ht_hi < 1 && ih.ht_lo < ih.ht_hi); /* upsizing: less heat lost */
  bk_engine_map_free(b);
out:
  en_map_free(p);
  en_map_free(h);
  en_map_free(fr);
  en_map_free(m);
}

static void test_knock(void) {
  write_map("quad.csv", 4e-7, META, 1000);
  en_map *m = read_map("quad.csv");
  CHECK(m != NULL);
  if (!m) return;
  /* Eq. 5 against the analytic surface: q(tau x^(1/3)) / (q(tau) x^(1/3)); speed line 2 is
   * 2000 rpm */
  const double x = 1.25, s = cbrt(x);
  for (double T = 20; T <= 150; T += 65) {
    const double tau = T - ct_of(2000);
    CHECK_NEAR(en_knock_fratio(m, 2, T, x), q_of(4e-7, tau * s) / (q_of(4e-7, tau) * s), 2e-5);
  }
  CHECK(isnan(en_knock_fratio(m, 2, 199, x))); /* tau x^(1/3) beyond WOT */
  const unsigned hf = EN_SCALE_HEAT | EN_SCALE_FRICTION;
  en_scale_info ia, ib, id, ie;
  en_map *up = scale(m, 2.5, 4, EN_SCALE_ALL, &ia), *up0 = scale(m, 2.5, 4, hf, &ib);
  en_map *dn = scale(m, 1.6, 4, EN_SCALE_ALL, &id), *dn0 = scale(m, 1.6, 4, hf, &ie);
  CHECK(up && up0 && dn && dn0);
  if (up && up0 && dn && dn0) {
    /* upsizing: Eq. 6 fitted on the points with fratio > 1, Eq. 7 >= 1 everywhere */
    CHECK(ia.knock_done && ia.knock_n >= EN_KNOCK_MIN_POINTS && !ia.knock_why);
    CHECK(ia.knock_max > 1.001);
    double lo = INFINITY, hi = 0;
    for (long c = 0; c < up->fuel->n; c++) {
      lo = tl_min(lo, up->fuel->v[c] / up0->fuel->v[c]);
      hi = tl_max(hi, up->fuel->v[c] / up0->fuel->v[c]);
    }
    CHECK(lo >= 1 - TOL);
    CHECK_NEAR(hi, ia.knock_max, 0.01);
    /* downsizing: no knock adjustment (the paper applies it only when upsizing) */
    CHECK(!id.knock_done && id.knock_why && strstr(id.knock_why, "upsizing"));
    int same = dn->fuel->n == dn0->fuel->n;
    for (long c = 0; same && c < dn->fuel->n; c++) same &= dn->fuel->v[c] == dn0->fuel->v[c];
    CHECK(same);
    /* the scaled map written and read back by the engine block's reader */
    bd_err e = {0};
    CHECK(en_map_write(up, "# scaled\n", path("up.csv"), &e) == 0);
    bk_engine_map *b = bk_engine_map_read(path("up.csv"), BK_MAP_ENVELOPE, 0, &e);
    CHECK(b != NULL);
    if (b) {
      CHECK_NEAR(b->displacement, 2.5e-3, 1e-12);
      CHECK(b->fuel->n == up->fuel->n);
    }
    bk_engine_map_free(b);
    en_map *r = read_map("up.csv");
    CHECK(r && r->cylinders == 4);
    /* en_diff: a map against itself is 0; the knock adjustment only adds fuel */
    en_diff *d0 = r ? en_diff_alloc(r, up, 40, 40, &e) : NULL;
    CHECK(d0 && d0->n > 100 && fabs(d0->mean) < 1e-9 && fabs(d0->min) < 1e-9 && fabs(d0->max) < 1e-9);
    en_diff *d1 = en_diff_alloc(up, up0, 40, 40, &e);
    CHECK(d1 && d1->min >= -1e-5 && d1->max > 0);
    en_diff_free(d0);
    en_diff_free(d1);
    en_map_free(r);
  }
  en_map_free(up);
  en_map_free(up0);
  en_map_free(dn);
  en_map_free(dn0);
  en_map_free(m);
}

/* each refusal names the source and says why */
static void expect_error(const en_map *m, double disp_L, int cyl, const char *text) {
  bd_err e = {0};
  const en_scale_opts o = {disp_L * 1e-3, cyl, EN_SCALE_ALL, 0};
  en_map *r = en_map_scale(m, "src.csv", &o, NULL, &e);
  CHECK(r == NULL);
  CHECK_HAS(e.msg, "src.csv: ");
  CHECK_HAS(e.msg, text);
  en_map_free(r);
}

static void test_errors(void) {
  write_map("nometa.csv", 0, "# lhv_MJ_per_kg=42.6681", 1000);
  write_map("nocyl.csv", 0, "# displacement_L=2.0 lhv_MJ_per_kg=42.6681", 1000);
  write_map("slow.csv", 0, META, 50);
  write_map("lin.csv", 0, META, 1000);
  en_map *a = read_map("nometa.csv"), *b = read_map("nocyl.csv"), *c = read_map("slow.csv");
  en_map *m = read_map("lin.csv");
  CHECK(a && b && c && m);
  if (a && b && c && m) {
    expect_error(a, 1.5, 4, "no displacement");
    expect_error(b, 1.5, 4, "no cylinder count");
    expect_error(c, 1.5, 4, "lowest speed is 50 rpm");
    expect_error(m, 1.5, 5, "5 cylinders");
    expect_error(m, 30, 4, "per cylinder");
    expect_error(m, 0.3, 4, "per cylinder");
    expect_error(m, 0.48, 4, "factor 0.24"); /* 0.12 L per cylinder, a quarter of 0.5 L */
  }
  en_map_free(a);
  en_map_free(b);
  en_map_free(c);
  en_map_free(m);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_engine_scale.XXXXXX");
  if (!mkdtemp(tmpdir)) return 99;
  test_equations();
  test_identity();
  test_steps();
  test_knock();
  test_errors();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
  return tl_done("test_engine_scale");
}
