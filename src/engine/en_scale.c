/* en_scale.c: engine scaling of a gridded map (paper, "Engine Scaling": proportional resizing,
 * Eq. 1 heat transfer, Eq. 2 friction, Eq. 4-7 knock) and the BSFC difference of two maps. */
#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_multifit.h>

#include "en_scale.h"
#include "powertrain/engine_map.h"

#define MAX_GRID_POINTS 1000000L /* as en_grid.c: a finer grid is a mistake in the step */

/* v rounded to the 6 significant digits of the file (as en_grid.c), so the map in memory is
 * the map read back from its file. */
static double round6(double v) {
  char b[32];
  snprintf(b, sizeof b, "%.6g", v);
  return strtod(b, NULL);
}

double en_ht_factor(double x, double w) {
  assert(x > 0 && w > 0);
  /* paper Eq. 1: 1 + ((V_new / V_orig)^(-1/11.5) - 1) * 1250 / N, N in rpm */
  return 1.0 + (pow(x, -EN_HT_EXP) - 1.0) * EN_HT_RPM / (w / EN_RPM);
}

double en_fric_dtorque(int cyl0, double disp0, int cyl1, double disp1) {
  assert(en_arch_known(cyl0) && en_arch_known(cyl1) && disp0 > 0 && disp1 > 0);
  /* paper Eq. 2 for each engine; the proportional resizing keeps the source's FMEP, the new
   * engine has its own: the difference in mean effective pressure becomes a brake torque of a
   * four-stroke engine (one cycle, work mep * Vd, per two revolutions) */
  const double f0 = en_fmep_eq2(cyl0, disp0 / cyl0), f1 = en_fmep_eq2(cyl1, disp1 / cyl1);
  return -(f1 - f0) * disp1 / (4.0 * M_PI);
}

/* ---- one speed line of a map as a function of torque -------------------------------------- */

/* Steffen's monotone spline of the fuel along speed breakpoint i of m (gsl_interp_steffen),
 * held below the first torque breakpoint, the last interval's line above the last. */
typedef struct line_fn {
  const en_map *m;
  gsl_interp *it;   /* over the torque breakpoints */
  gsl_interp_accel *acc;
  const double *y;  /* the fuel of line i, kg/s */
} line_fn;

static int line_alloc(line_fn *L, const en_map *m) {
  memset(L, 0, sizeof *L);
  L->m = m;
  L->it = gsl_interp_alloc(gsl_interp_steffen, (size_t)m->fuel->len[1]);
  L->acc = gsl_interp_accel_alloc();
  return L->it && L->acc ? 0 : -1;
}

static void line_free(line_fn *L) {
  if (L->it) gsl_interp_free(L->it);
  if (L->acc) gsl_interp_accel_free(L->acc);
}

static int line_set(line_fn *L, int i) {
  const bk_table *t = L->m->fuel;
  const int nt = t->len[1];
  L->y = t->v + (long)i * nt;
  gsl_interp_accel_reset(L->acc);
  return gsl_interp_init(L->it, t->bp[1], L->y, (size_t)nt) == GSL_SUCCESS ? 0 : -1;
}

static double line_eval(line_fn *L, double T) {
  const bk_table *t = L->m->fuel;
  const int nt = t->len[1];
  const double *x = t->bp[1];
  if (T <= x[0]) return L->y[0];
  if (T >= x[nt - 1])
    return L->y[nt - 1] + (L->y[nt - 1] - L->y[nt - 2]) / (x[nt - 1] - x[nt - 2]) * (T - x[nt - 1]);
  double v;
  if (gsl_interp_eval_e(L->it, x, L->y, T, L->acc, &v) != GSL_SUCCESS) return NAN;
  return v;
}

/* Eq. 5 on a prepared line: f(w, tau x^(1/3)) / (f(w, tau) x^(1/3)), tau = T - CT (the CT
 * curve shifts brake to indicated torque, paper); NAN above WOT. */
static double fratio(line_fn *L, int i, double T, double x) {
  const en_map *m = L->m;
  const double ct = m->ct[i], s = pow(x, EN_KNOCK_EXP), tau = T - ct, Thi = ct + tau * s;
  if (!(tau > 0) || Thi > m->wot[i]) return NAN;
  const double f = line_eval(L, T), fhi = line_eval(L, Thi);
  if (!(f > 0)) return NAN;
  return fhi / (f * s);
}

double en_knock_fratio(const en_map *m, int i, double T, double x) {
  assert(m && i >= 0 && i < m->fuel->len[0] && x > 0);
  line_fn L;
  double r = NAN;
  if (!line_alloc(&L, m) && !line_set(&L, i)) r = fratio(&L, i, T, x);
  line_free(&L);
  return r;
}

/* ---- the knock regression (Eq. 5-6) -------------------------------------------------------- */

/* Eq. 6 by ordinary least squares (gsl_multifit_linear) over the source points between CT and
 * WOT whose Eq. 5 ratio exceeds 1. Sets info->knock_n, b; 1 fitted, 0 too few points, -1 out of
 * memory. */
static int knock_fit(const en_map *m, double x, en_scale_info *info) {
  const bk_table *t = m->fuel;
  const int ns = t->len[0], nt = t->len[1];
  line_fn L;
  double *pts = malloc(sizeof(double) * 3 * (size_t)ns * (size_t)nt); /* tau, rpm, ratio */
  int n = 0, rc = -1;
  if (!pts || line_alloc(&L, m)) {
    free(pts);
    return -1;
  }
  for (int i = 0; i < ns; i++) {
    if (line_set(&L, i)) goto done;
    for (int j = 0; j < nt; j++) {
      const double T = t->bp[1][j];
      if (T <= m->ct[i] || T > m->wot[i]) continue;
      const double r = fratio(&L, i, T, x);
      if (!(r > 1)) continue; /* knock-limited points only (paper); NAN (beyond WOT) too */
      pts[3 * n] = T - m->ct[i];
      pts[3 * n + 1] = t->bp[0][i] / EN_RPM;
      pts[3 * n + 2] = r;
      n++;
    }
  }
  info->knock_n = n;
  if (n < EN_KNOCK_MIN_POINTS) {
    rc = 0;
    goto done;
  }
  gsl_matrix *X = gsl_matrix_alloc((size_t)n, EN_KNOCK_NCOEF);
  gsl_vector *y = gsl_vector_alloc((size_t)n), *c = gsl_vector_alloc(EN_KNOCK_NCOEF);
  gsl_matrix *cov = gsl_matrix_alloc(EN_KNOCK_NCOEF, EN_KNOCK_NCOEF);
  gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc((size_t)n, EN_KNOCK_NCOEF);
  if (X && y && c && cov && w) {
    for (int r = 0; r < n; r++) {
      const double tau = pts[3 * r], N = pts[3 * r + 1];
      gsl_matrix_set(X, (size_t)r, 0, 1.0);
      gsl_matrix_set(X, (size_t)r, 1, tau);
      gsl_matrix_set(X, (size_t)r, 2, N);
      gsl_matrix_set(X, (size_t)r, 3, tau * N);
      gsl_vector_set(y, (size_t)r, pts[3 * r + 2]);
    }
    double chisq;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    const int st = gsl_multifit_linear(X, y, c, cov, &chisq, w);
    gsl_set_error_handler(old);
    if (st == GSL_SUCCESS) {
      for (int k = 0; k < EN_KNOCK_NCOEF; k++) info->b[k] = gsl_vector_get(c, (size_t)k);
      rc = 1;
    } else {
      rc = 0;
    }
  }
  gsl_matrix_free(X);
  gsl_vector_free(y);
  gsl_vector_free(c);
  gsl_matrix_free(cov);
  gsl_multifit_linear_free(w);
done:
  line_free(&L);
  free(pts);
  return rc;
}

/* Eq. 7 at indicated torque tau (N*m of the source engine) and speed N (rpm). */
static double knock_factor(const double *b, double tau, double N) {
  return fmax(1.0, b[0] + b[1] * tau + b[2] * N + b[3] * tau * N);
}

/* ---- the scaling ---------------------------------------------------------------------------- */

/* Set the error (naming the source map), free the map being built, return NULL. */
#define FAIL(...)                        \
  do {                                   \
    bd_err_set(e, sn, 0, __VA_ARGS__);   \
    en_map_free(m);                      \
    return NULL;                         \
  } while (0)

en_map *en_map_scale(const en_map *src, const char *sn, const en_scale_opts *o,
                     en_scale_info *info, bd_err *e) {
  assert(src && src->fuel && src->fuel->ndim == 2 && o);
  en_map *m = NULL;
  en_scale_info dummy;
  if (!info) info = &dummy;
  memset(info, 0, sizeof *info);
  const bk_table *t = src->fuel;
  const int ns = t->len[0], nt0 = t->len[1];
  /* what the steps need from the source */
  if (!(src->displacement > 0))
    FAIL("the map's header gives no displacement (a '# displacement_L=...' "
                "line): scaling needs the source's displacement");
  if (!en_arch_known(src->cylinders))
    FAIL("the map's header gives no cylinder count of the paper's Eq. 2 (3, 4, 6 or 8 "
         "as 'cylinders=N' on its '# displacement_L=' line; found %d): the friction "
         "adjustment needs it", src->cylinders);
  if (!en_arch_known(o->cylinders))
    FAIL("%d cylinders: the paper's Eq. 2 gives friction for 3 (I3), 4 "
                "(I4), 6 (V6) and 8 (V8) cylinders only", o->cylinders);
  if (nt0 < 3 || ns < 2)
    FAIL("the map has %d speeds and %d torques: scaling needs at least 2 "
                "and 3", ns, nt0);
  const double v0 = src->displacement / src->cylinders, v1 = o->displacement / o->cylinders;
  if (!(v1 >= EN_SCALE_MIN_VCYL && v1 <= EN_SCALE_MAX_VCYL))
    FAIL("%.4g L over %d cylinders is %.3g L per cylinder: the scaling "
                "is for light-duty engines, 0.1 to 2 L per cylinder (paper Eq. 2)",
                o->displacement * 1e3, o->cylinders, v1 * 1e3);
  const double k = o->displacement / src->displacement, x = v1 / v0;
  if (!(x >= 1 / EN_SCALE_MAX_X && x <= EN_SCALE_MAX_X))
    FAIL("the cylinder volume would change by a factor %.3g (%.3g to %.3g L): "
                "the scaling is limited to factors 1/4 to 4", x, v0 * 1e3, v1 * 1e3);
  const double w_min = t->bp[0][0];
  if ((o->steps & EN_SCALE_HEAT) && w_min < EN_SCALE_MIN_RPM * EN_RPM * (1 - 1e-9))
    FAIL("the map's lowest speed is %g rpm: the heat-transfer adjustment "
                "(paper Eq. 1, 1250 rpm / N) needs speeds of at least %g rpm",
                w_min / EN_RPM, EN_SCALE_MIN_RPM);
  const double s = o->dT > 0 ? o->dT : t->bp[1][1] - t->bp[1][0];
  assert(s > 0);
  info->k = k;
  info->x = x;
  info->fmep0 = en_fmep_eq2(src->cylinders, v0);
  info->fmep1 = en_fmep_eq2(o->cylinders, v1);
  const double dT = (o->steps & EN_SCALE_FRICTION)
                        ? en_fric_dtorque(src->cylinders, src->displacement, o->cylinders,
                                          o->displacement)
                        : 0.0;
  info->dT_fric = dT;
  info->ht_lo = info->ht_hi = 1;
  if (o->steps & EN_SCALE_HEAT) {
    info->ht_lo = en_ht_factor(x, t->bp[0][0]);
    info->ht_hi = en_ht_factor(x, t->bp[0][ns - 1]);
  }
  /* knock: only when the cylinder volume grows (paper) */
  if (!(o->steps & EN_SCALE_KNOCK))
    info->knock_why = "not asked for";
  else if (!(x > 1))
    info->knock_why = "the cylinder volume does not grow (the paper applies Eq. 7 only when "
                      "upsizing)";
  else {
    const int r = knock_fit(src, x, info);
    if (r < 0) FAIL("out of memory");
    if (r == 0)
      info->knock_why = "too few points of the source map with fratio > 1 (Eq. 5) to fit Eq. 6";
    else
      info->knock_done = 1;
  }

  /* the envelope of the scaled engine and its torque grid: the image of the source's range in
   * multiples of s, widened to cover [min CT, max WOT] */
  double ct_min = 0, wot_max = 0;
  for (int i = 0; i < ns; i++) {
    const double ct = k * src->ct[i] + dT, wot = k * src->wot[i] + dT;
    if (i == 0 || ct < ct_min) ct_min = ct;
    if (i == 0 || wot > wot_max) wot_max = wot;
  }
  const double lo = k * t->bp[1][0] + dT, hi = k * t->bp[1][nt0 - 1] + dT;
  const long j0 = (long)fmin(ceil(lo / s - 1e-9), floor(ct_min / s + 1e-9));
  const long j1 = (long)fmax(floor(hi / s + 1e-9), ceil(wot_max / s - 1e-9));
  const long nt = j1 - j0 + 1;
  if (nt < 3 || (long)ns * nt > MAX_GRID_POINTS)
    FAIL("the scaled grid would have %d speeds x %ld torques (at most %ld "
                "points): give a larger --torque-step", ns, nt, MAX_GRID_POINTS);
  char msg[256];
  m = calloc(1, sizeof *m);
  if (!m) FAIL("out of memory");
  m->fuel = bk_table_alloc(2, (int[]){ns, (int)nt}, msg, sizeof msg);
  m->wot = malloc(sizeof(double) * (size_t)ns);
  m->ct = malloc(sizeof(double) * (size_t)ns);
  if (!m->fuel || !m->wot || !m->ct) FAIL("out of memory");
  m->displacement = o->displacement;
  m->cylinders = o->cylinders;
  memcpy(m->fuel_name, src->fuel_name, sizeof m->fuel_name);
  m->lhv = src->lhv;
  bk_table *u = m->fuel;
  memcpy(u->bp[0], t->bp[0], sizeof(double) * (size_t)ns);
  for (long j = 0; j < nt; j++) u->bp[1][j] = round6((double)(j0 + j) * s);
  line_fn L;
  if (line_alloc(&L, src)) {
    line_free(&L);
    FAIL("out of memory");
  }
  info->knock_max = 1;
  for (int i = 0; i < ns; i++) {
    const double w = t->bp[0][i], N = w / EN_RPM;
    m->wot[i] = round6(k * src->wot[i] + dT);
    m->ct[i] = round6(k * src->ct[i] + dT);
    const double ht = (o->steps & EN_SCALE_HEAT) ? en_ht_factor(x, w) : 1.0;
    if (line_set(&L, i)) {
      line_free(&L);
      FAIL("the fuel along %g rpm cannot be interpolated", N);
    }
    for (long j = 0; j < nt; j++) {
      const double T = u->bp[1][j];
      /* the source torque this point comes from: T = k Ts + dT */
      double f = k * line_eval(&L, (T - dT) / k) * ht;
      if (info->knock_done) {
        const double Tc = fmin(fmax(T, m->ct[i]), m->wot[i]); /* held beyond the envelope */
        const double kf = knock_factor(info->b, (Tc - m->ct[i]) / k, N);
        f *= kf;
        if (T > m->ct[i] && T <= m->wot[i] && kf > info->knock_max) {
          info->knock_max = kf;
          info->knock_w = w;
          info->knock_T = T;
        }
      }
      if (!(f > 0) || !isfinite(f)) {
        line_free(&L);
        FAIL("the scaled fuel flow comes out %g g/s at %g rpm, %g N*m: the "
                    "source map cannot be extrapolated that far", f * 1e3, N, T);
      }
      u->v[i * nt + j] = round6(f * 1e3) * 1e-3;
    }
  }
  line_free(&L);
  /* the limits of an engine data file (bk_engine_map_check), so the result reads back */
  for (int i = 0; i < ns; i++)
    for (long j = 0; j < nt; j++) {
      const double w = u->bp[0][i], T = u->bp[1][j], f = u->v[i * nt + j];
      if (fabs(T) > BK_MAP_MAX_TORQUE || fabs(m->wot[i]) > BK_MAP_MAX_TORQUE ||
          fabs(m->ct[i]) > BK_MAP_MAX_TORQUE)
        FAIL("scaled, the map reaches %g N*m at %g rpm (at most %g N*m in an "
                    "engine data file)", fmax(fabs(T), fabs(m->wot[i])), w / EN_RPM,
                    BK_MAP_MAX_TORQUE);
      if (f > BK_MAP_MAX_FUEL)
        FAIL("scaled, the fuel flow reaches %g g/s at %g rpm, %g N*m (at most "
                    "1000 g/s in an engine data file)", f * 1e3, w / EN_RPM, T);
      if (m->lhv > 0 && T > 0 && w > 0 && T * w / (f * m->lhv) > BK_MAP_MAX_BTE)
        FAIL("scaled, the brake thermal efficiency would be %.1f %% at %g rpm, "
                    "%g N*m (at most 50 %% in an engine data file)",
                    100 * T * w / (f * m->lhv), w / EN_RPM, T);
    }
  for (int i = 0; i < ns; i++)
    if (!(m->wot[i] > m->ct[i]))
      FAIL("scaled, the WOT torque %g N*m at %g rpm is not above the "
                  "closed-throttle torque %g N*m", m->wot[i], u->bp[0][i] / EN_RPM, m->ct[i]);
  int dim;
  if (bk_table_check(u, &dim, msg, sizeof msg)) {
    bd_err_set(e, sn, 0, "scaled grid: %s", msg);
    en_map_free(m);
    return NULL;
  }
  return m;
}

/* ---- the BSFC difference of two maps -------------------------------------------------------- */

void en_diff_free(en_diff *d) {
  if (!d) return;
  free(d->w);
  free(d->T);
  free(d->d);
  free(d->wot_a);
  free(d->wot_b);
  free(d);
}

en_diff *en_diff_alloc(const en_map *a, const en_map *b, int nw, int nt, bd_err *e) {
  assert(a && b && nw >= 2 && nt >= 1);
  const bk_table *ta = a->fuel, *tb = b->fuel;
  const double w0 = fmax(ta->bp[0][0], tb->bp[0][0]);
  const double w1 = fmin(ta->bp[0][ta->len[0] - 1], tb->bp[0][tb->len[0] - 1]);
  if (!(w1 > w0)) {
    bd_err_set(e, NULL, 0, "the two maps share no speed range (%g-%g rpm and %g-%g rpm)",
               ta->bp[0][0] / EN_RPM, ta->bp[0][ta->len[0] - 1] / EN_RPM,
               tb->bp[0][0] / EN_RPM, tb->bp[0][tb->len[0] - 1] / EN_RPM);
    return NULL;
  }
  en_diff *d = calloc(1, sizeof *d);
  if (!d || !(d->w = malloc(sizeof(double) * (size_t)nw)) ||
      !(d->T = malloc(sizeof(double) * (size_t)nt)) ||
      !(d->d = malloc(sizeof(double) * (size_t)nw * (size_t)nt)) ||
      !(d->wot_a = malloc(sizeof(double) * (size_t)nw)) ||
      !(d->wot_b = malloc(sizeof(double) * (size_t)nw))) {
    en_diff_free(d);
    bd_err_set(e, NULL, 0, "out of memory");
    return NULL;
  }
  d->nw = nw;
  d->nt = nt;
  double tmax = 0;
  for (int i = 0; i < nw; i++) {
    d->w[i] = w0 + (w1 - w0) * i / (nw - 1);
    d->wot_a[i] = en_map_wot(a, d->w[i]);
    d->wot_b[i] = en_map_wot(b, d->w[i]);
    tmax = fmax(tmax, fmax(d->wot_a[i], d->wot_b[i]));
  }
  if (!(tmax > 0)) {
    en_diff_free(d);
    bd_err_set(e, NULL, 0, "neither map has a positive WOT torque");
    return NULL;
  }
  for (int j = 0; j < nt; j++) d->T[j] = tmax * (j + 1) / nt;
  double sum = 0, sq = 0;
  for (int i = 0; i < nw; i++) {
    const double top = fmin(d->wot_a[i], d->wot_b[i]);
    for (int j = 0; j < nt; j++) {
      const double T = d->T[j];
      double v = NAN;
      if (T <= top) {
        const double fa = en_map_fuel(a, d->w[i], T), fb = en_map_fuel(b, d->w[i], T);
        if (fb > 0) v = fa / fb - 1;
      }
      d->d[(long)i * nt + j] = v;
      if (isnan(v)) continue;
      if (d->n == 0 || v < d->min) {
        d->min = v;
        d->w_min = d->w[i];
        d->T_min = T;
      }
      if (d->n == 0 || v > d->max) {
        d->max = v;
        d->w_max = d->w[i];
        d->T_max = T;
      }
      sum += v;
      sq += v * v;
      d->n++;
    }
  }
  if (d->n == 0) {
    en_diff_free(d);
    bd_err_set(e, NULL, 0, "the two maps share no point below both WOT curves");
    return NULL;
  }
  d->mean = sum / d->n;
  d->rms = sqrt(sq / d->n);
  return d;
}
