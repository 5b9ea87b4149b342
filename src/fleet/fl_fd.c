/* fl_fd.c: final drive rule: N/V rows, target rpm at 60 mph fit (GSL), axle ratio for a target. */
#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "bd_csv.h"
#include "fl.h"

void fl_nv_free(fl_nv_set *s) {
  if (!s) return;
  free(s->row);
  free(s->file);
  free(s);
}

/* value of row r, column col, > 0 (>= 0 when zero_ok), else an error naming the row and
 * column */
static int positive(const bd_csv *c, int r, int col, int zero_ok, double *v, bd_err *e) {
  *v = bd_csv_at(c, r, col);
  if (!(*v > 0) && !(zero_ok && *v == 0))
    return bd_err_set(e, c->file, c->line[r], "column %d (%s): must be %s, got '%s'", col + 1,
                      BD_QUOTE(c->header[col]), zero_ok ? ">= 0" : "> 0",
                      BD_QUOTE(bd_csv_text(c, r, col)));
  return 0;
}

fl_nv_set *fl_nv_read(const char *path, bd_err *e) {
  assert(path);
  bd_csv *c = bd_csv_read_text(path, e);
  if (!c) return NULL;
  fl_nv_set *s = NULL;
  int cd = bd_csv_column(c, "displacement", e);
  int cn = cd < 0 ? -1 : bd_csv_column(c, "n_v_ratio", e);
  if (cn < 0) goto fail;
  /* litres: the header's unit (displacement_L) was converted to m^3 at load */
  bd_unit litre;
  int ok = bd_unit_parse("L", &litre);
  assert(ok == 0);
  (void)ok;
  if (c->has_unit[cd] && !bd_unit_same_dim(&c->unit[cd], &litre)) {
    bd_err_set(e, c->file, c->header_line, "column %d (%s): not a volume", cd + 1,
               BD_QUOTE(c->header[cd]));
    goto fail;
  }
  if (c->has_unit[cn] && !bd_unit_is_dimensionless(&c->unit[cn])) {
    bd_err_set(e, c->file, c->header_line, "column %d (%s): N/V is rpm per mph, not a unit",
               cn + 1, BD_QUOTE(c->header[cn]));
    goto fail;
  }
  int ca = bd_csv_find(c, "axle_ratio");
  if (ca >= 0 && bd_csv_check_numeric(c, ca, e)) goto fail;
  int ct = bd_csv_find(c, "trans_type_code");
  int cdr = bd_csv_find(c, "drive_code");
  int ch = bd_csv_find(c, "hybrid_suspect_reasons");
  s = calloc(1, sizeof *s);
  if (!s || !(s->file = strdup(path)) ||
      !(s->row = calloc((size_t)c->nrows, sizeof *s->row))) {
    bd_err_set(e, path, 0, "out of memory");
    goto fail;
  }
  for (int r = 0; r < c->nrows; r++) {
    fl_nv_row *w = &s->row[s->n];
    w->line = c->line[r];
    double d;
    if (positive(c, r, cd, 0, &d, e) || positive(c, r, cn, 1, &w->nv, e)) goto fail;
    if (w->nv == 0) { /* the list's 0: N/V not reported */
      if (!s->nskipped++) s->skipped_line = w->line;
      continue;
    }
    w->disp_L = c->has_unit[cd] ? bd_unit_from_si(&litre, d) : d;
    w->rpm60 = 60.0 * w->nv; /* N/V [rpm/mph] x 60 mph */
    if (ca >= 0 && positive(c, r, ca, 1, &w->axle, e)) goto fail;
    w->manual = ct >= 0 && strcmp(bd_csv_text(c, r, ct), "M") == 0;
    w->hybrid = ch >= 0 && bd_csv_text(c, r, ch)[0] != '\0';
    w->drive = -1;
    if (cdr >= 0) {
      fl_drive dv;
      if (fl_drive_parse(bd_csv_text(c, r, cdr), &dv)) {
        bd_err_set(e, c->file, c->line[r], "column %d (%s): unknown drive code '%s' (F, R, A, 4)",
                   cdr + 1, BD_QUOTE(c->header[cdr]), BD_QUOTE(bd_csv_text(c, r, cdr)));
        goto fail;
      }
      w->drive = (int)dv;
    }
    s->n++;
  }
  bd_csv_free(c);
  return s;
fail:
  fl_nv_free(s);
  bd_csv_free(c);
  return NULL;
}

int fl_nv_selected(const fl_nv_row *r, unsigned sel) {
  assert(r);
  if ((sel & FL_SEL_NO_HYBRID) && r->hybrid) return 0;
  if ((sel & FL_SEL_NO_MANUAL) && r->manual) return 0;
  if ((sel & FL_SEL_ONLY_MANUAL) && !r->manual) return 0;
  if ((sel & FL_SEL_ONLY_FWD) && r->drive != FL_FWD) return 0;
  if ((sel & FL_SEL_ONLY_RWD) && r->drive != FL_RWD) return 0;
  if ((sel & FL_SEL_ONLY_AWD) && r->drive != FL_AWD) return 0;
  return 1;
}

int fl_fd_fit_xy(const double *disp_L, const double *rpm60, int n, fl_fd_fit *fit, bd_err *e) {
  assert(disp_L && rpm60 && fit);
  memset(fit, 0, sizeof *fit);
  if (n < 3) return bd_err_set(e, NULL, 0, "final drive fit: %d rows, at least 3 needed", n);
  double *x = malloc(sizeof(double) * (size_t)n), *res = malloc(sizeof(double) * (size_t)n);
  if (!x || !res) {
    free(x);
    free(res);
    return bd_err_set(e, NULL, 0, "out of memory");
  }
  fit->disp_min = fit->disp_max = disp_L[0];
  for (int i = 0; i < n; i++) {
    assert(disp_L[i] > 0);
    x[i] = log(disp_L[i]);
    fit->disp_min = fmin(fit->disp_min, disp_L[i]);
    fit->disp_max = fmax(fit->disp_max, disp_L[i]);
  }
  if (!(fit->disp_max > fit->disp_min)) {
    free(x);
    free(res);
    return bd_err_set(e, NULL, 0, "final drive fit: every row has the same displacement");
  }
  double c0, c1, c00, c01, c11, sumsq;
  gsl_fit_linear(x, 1, rpm60, 1, (size_t)n, &c0, &c1, &c00, &c01, &c11, &sumsq);
  fit->c0 = c0;
  fit->c1 = c1;
  fit->cov[0][0] = c00;
  fit->cov[0][1] = fit->cov[1][0] = c01;
  fit->cov[1][1] = c11;
  fit->n = n;
  for (int i = 0; i < n; i++) res[i] = rpm60[i] - (c0 + c1 * x[i]);
  fit->rms = sqrt(sumsq / n);
  fit->sd = sqrt(sumsq / (n - 2));
  double tss = gsl_stats_tss(rpm60, 1, (size_t)n);
  fit->r2 = tss > 0 ? 1 - sumsq / tss : 1;
  gsl_sort(res, 1, (size_t)n);
  fit->p5 = gsl_stats_quantile_from_sorted_data(res, 1, (size_t)n, 0.05);
  fit->p25 = gsl_stats_quantile_from_sorted_data(res, 1, (size_t)n, 0.25);
  fit->p50 = gsl_stats_quantile_from_sorted_data(res, 1, (size_t)n, 0.50);
  fit->p75 = gsl_stats_quantile_from_sorted_data(res, 1, (size_t)n, 0.75);
  fit->p95 = gsl_stats_quantile_from_sorted_data(res, 1, (size_t)n, 0.95);
  free(x);
  free(res);
  return 0;
}

int fl_fd_fit_rows(const fl_nv_set *s, unsigned sel, fl_fd_fit *fit, bd_err *e) {
  assert(s && fit);
  double *d = malloc(sizeof(double) * (size_t)(s->n ? s->n : 1));
  double *y = malloc(sizeof(double) * (size_t)(s->n ? s->n : 1));
  if (!d || !y) {
    free(d);
    free(y);
    return bd_err_set(e, s->file, 0, "out of memory");
  }
  int n = 0;
  for (int i = 0; i < s->n; i++)
    if (fl_nv_selected(&s->row[i], sel)) {
      d[n] = s->row[i].disp_L;
      y[n++] = s->row[i].rpm60;
    }
  int st = n < 3 ? bd_err_set(e, s->file, 0, "final drive fit: %d rows selected, at least 3 "
                                 "needed", n)
                 : fl_fd_fit_xy(d, y, n, fit, e);
  free(d);
  free(y);
  return st;
}

double fl_fd_target_rpm(const fl_fd_fit *fit, double disp_L, fl_vintage v) {
  assert(fit && disp_L > 0);
  double present = fit->c0 + fit->c1 * log(disp_L);
  return v == FL_FUTURE ? present - FL_FUTURE_DROP_RPM : present;
}

double fl_fd_axle_ratio(double rpm60, double top, double radius) {
  assert(rpm60 > 0 && top > 0 && radius > 0);
  double w = rpm60 * 2 * M_PI / 60; /* rad/s */
  return w * radius / (FL_MPH60 * top);
}
