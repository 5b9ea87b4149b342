/* bd_compare.c: result-vs-reference comparison of CSV logs: tolerances, alignment, report. */
#include "bd_compare.h"

#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- glob and tolerances ---- */

int bd_compare_glob(const char *p, const char *s) {
  /* fnmatch(3) without flags: '*' and '?' match any character, '/' and a leading '.' too */
  return fnmatch(p, s, 0) == 0;
}

bd_compare_tol *bd_compare_tol_new(double abstol, double reltol) {
  bd_compare_tol *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  t->abstol = abstol;
  t->reltol = reltol;
  return t;
}

static void rule_free(bd_compare_rule *r) {
  free(r->pattern);
  free(r->file);
}

void bd_compare_tol_free(bd_compare_tol *t) {
  if (!t) return;
  for (int i = 0; i < t->nrule; i++) rule_free(&t->rule[i]);
  free(t->rule);
  free(t);
}

int bd_compare_tol_add(bd_compare_tol *t, const char *pattern, double abstol, double reltol,
                       const char *file, int line, bd_err *e) {
  if (!pattern || !*pattern) return bd_err_set(e, file, line, "empty signal pattern");
  if (!(abstol >= 0) || !isfinite(abstol))
    return bd_err_set(e, file, line, "absolute tolerance %g is not a finite number >= 0", abstol);
  if (!(reltol >= 0) || !isfinite(reltol))
    return bd_err_set(e, file, line, "relative tolerance %g is not a finite number >= 0", reltol);
  if (t->nrule >= t->caprule) {
    int nc = t->caprule ? t->caprule * 2 : 16;
    bd_compare_rule *nr = realloc(t->rule, sizeof *nr * (size_t)nc);
    if (!nr) return bd_err_set(e, file, line, "out of memory");
    t->rule = nr;
    t->caprule = nc;
  }
  bd_compare_rule *r = &t->rule[t->nrule];
  r->pattern = strdup(pattern);
  r->file = file ? strdup(file) : NULL;
  r->abstol = abstol;
  r->reltol = reltol;
  r->line = line;
  if (!r->pattern || (file && !r->file)) {
    rule_free(r);
    return bd_err_set(e, file, line, "out of memory");
  }
  t->nrule++;
  return 0;
}

/* A tolerance field: a finite number >= 0, the whole token. */
static int parse_tol(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && !*end && errno != ERANGE && isfinite(*v) && *v >= 0 ? 0 : -1;
}

int bd_compare_tol_read(bd_compare_tol *t, const char *path, bd_err *e) {
  FILE *f = fopen(path, "r");
  if (!f) return bd_err_set(e, path, 0, "cannot open tolerance file: %s", strerror(errno));
  const int n0 = t->nrule;
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  int lineno = 0, rc = 0;
  while (rc == 0 && (len = getline(&line, &cap, f)) >= 0) {
    lineno++;
    if (memchr(line, '\0', (size_t)len)) {
      rc = bd_err_set(e, path, lineno, "binary data (NUL byte) in a tolerance file");
      break;
    }
    char *p = line;
    if (lineno == 1 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
        (unsigned char)p[2] == 0xBF)
      p += 3;
    char *hash = strchr(p, '#');
    if (hash) *hash = '\0';
    char *field[3], *save = NULL;
    int nf = 0;
    for (char *tok = strtok_r(p, " \t\r\n\v\f", &save); tok; tok = strtok_r(NULL, " \t\r\n\v\f", &save)) {
      if (nf < 3) field[nf] = tok;
      nf++;
    }
    if (nf == 0) continue;
    if (nf != 3) {
      rc = bd_err_set(e, path, lineno, "%d field%s; expected 'PATTERN ABSTOL RELTOL'", nf,
                      nf == 1 ? "" : "s");
      break;
    }
    double a, r;
    if (parse_tol(field[1], &a)) {
      rc = bd_err_set(e, path, lineno, "ABSTOL '%s' is not a finite number >= 0", field[1]);
      break;
    }
    if (parse_tol(field[2], &r)) {
      rc = bd_err_set(e, path, lineno, "RELTOL '%s' is not a finite number >= 0", field[2]);
      break;
    }
    rc = bd_compare_tol_add(t, field[0], a, r, path, lineno, e);
  }
  if (rc == 0 && ferror(f)) rc = bd_err_set(e, path, 0, "reading failed: %s", strerror(errno));
  free(line);
  fclose(f);
  if (rc) { /* all or nothing */
    while (t->nrule > n0) rule_free(&t->rule[--t->nrule]);
  }
  return rc;
}

const bd_compare_rule *bd_compare_tol_find(const bd_compare_tol *t, const char *name) {
  if (!t) return NULL;
  for (int i = t->nrule - 1; i >= 0; i--)
    if (bd_compare_glob(t->rule[i].pattern, name)) return &t->rule[i];
  return NULL;
}

/* ---- comparison ---- */

void bd_compare_free(bd_compare *c) {
  if (!c) return;
  for (int i = 0; i < c->nsig; i++) {
    free(c->sig[i].name);
    free(c->sig[i].unit);
    free(c->sig[i].result_unit);
  }
  free(c->sig);
  for (int i = 0; i < c->nextra; i++) free(c->extra[i]);
  free(c->extra);
  free(c->result_file);
  free(c->reference_file);
  free(c->time_unit);
  free(c);
}

/* The unit of column col as its header writes it ("mph" for "v[mph]" and "v_mph", "g/s" for
 * "fuel_g_per_s"); "" when the header has none. */
static char *unit_text(const bd_csv *t, int col) {
  if (!t->has_unit[col]) return strdup("");
  const char *r = t->header[col] + strlen(t->name[col]);
  if (*r == '[') return strndup(r + 1, strlen(r) >= 2 ? strlen(r) - 2 : 0);
  if (*r == '_') r++;
  char *u = malloc(strlen(r) + 1);
  if (!u) return NULL;
  char *w = u;
  while (*r) {
    if (!strncmp(r, "_per_", 5)) {
      *w++ = '/';
      r += 5;
    } else {
      *w++ = *r == '_' ? '*' : *r;
      r++;
    }
  }
  *w = '\0';
  return u;
}

/* The time column: the one whose bare name is "time"; its unit must be a time. */
static int time_column(const bd_csv *t, bd_err *e) {
  int col = -1;
  for (int i = 0; i < t->ncols; i++) {
    if (strcmp(t->name[i], "time")) continue;
    if (col >= 0)
      return bd_err_set(e, t->file, t->header_line, "columns %d and %d are both a time column",
                        col + 1, i + 1);
    col = i;
  }
  if (col < 0)
    return bd_err_set(e, t->file, t->header_line,
                      "no time column (a column named 'time', e.g. 'time[s]')");
  static const bd_unit sec = {1, 0, {0, 0, 1, 0, 0}};
  if (t->has_unit[col] && !bd_unit_same_dim(&t->unit[col], &sec))
    return bd_err_set(e, t->file, t->header_line, "column %d (%s): the time column's unit is "
                      "not a time", col + 1, t->header[col]);
  if (bd_csv_check_numeric(t, col, e) || bd_csv_check_increasing(t, col, e)) return -1;
  return col;
}

/* The only column other than skip whose bare name is name: its index, -1 if none, -2 (with e
 * set) when there are several. */
static int find_signal(const bd_csv *t, const char *name, int skip, bd_err *e) {
  int col = -1;
  for (int i = 0; i < t->ncols; i++) {
    if (i == skip || strcmp(t->name[i], name)) continue;
    if (col >= 0) {
      bd_err_set(e, t->file, t->header_line, "columns %d (%s) and %d (%s) have the same signal "
                 "name '%s'", col + 1, t->header[col], i + 1, t->header[i], name);
      return -2;
    }
    col = i;
  }
  return col;
}

/* Where each reference time falls in the result: the result value there is
 * y[j] + w * (y[j+1] - y[j]); inside is 0 for times outside the result's range. */
typedef struct align {
  int j;
  double w;
  int inside;
} align;

static void align_times(const bd_csv *res, int rt, const bd_csv *ref, int ft, align *al) {
  const int n = res->nrows;
  const double a = bd_csv_at(res, 0, rt), b = bd_csv_at(res, n - 1, rt);
  const double eps = 1e-9 * (b - a); /* printing round-off at the ends of the range */
  int j = 0;
  for (int i = 0; i < ref->nrows; i++) {
    double t = bd_csv_at(ref, i, ft);
    align *A = &al[i];
    A->j = 0;
    A->w = 0;
    A->inside = t >= a - eps && t <= b + eps;
    if (!A->inside || n == 1) continue;
    if (t < a) t = a;
    if (t > b) t = b;
    while (j < n - 2 && bd_csv_at(res, j + 1, rt) <= t) j++;
    double t0 = bd_csv_at(res, j, rt), t1 = bd_csv_at(res, j + 1, rt);
    double snap = 1e-9 * (t1 - t0); /* the same time, up to printing */
    A->j = j;
    if (t - t0 <= snap)
      A->w = 0;
    else if (t1 - t <= snap) {
      A->j = j + 1;
      A->w = 0;
    } else
      A->w = (t - t0) / (t1 - t0);
  }
}

static double interp(const bd_csv *res, int col, const align *A) {
  double y0 = bd_csv_at(res, A->j, col);
  if (A->w == 0) return y0;
  return y0 + A->w * (bd_csv_at(res, A->j + 1, col) - y0);
}

/* Compare one signal over the aligned points (statuses MISSING / UNIT are set by the caller). */
static void compare_signal(bd_compare_signal *s, const bd_csv *res, const bd_csv *ref, int ft,
                           const align *al) {
  const bd_unit *u = &ref->unit[s->ref_col], *ut = &ref->unit[ft];
  const double abs_si = s->abstol * u->scale;
  int worst = -1, worst_fail = -1; /* rows: largest |dev| overall / among failing points */
  double worst_dev = -1, worst_fail_dev = -1;
  for (int i = 0; i < ref->nrows; i++) {
    if (!al[i].inside) continue;
    s->npoints++;
    double r = bd_csv_at(ref, i, s->ref_col), x = interp(res, s->res_col, &al[i]);
    double dev = isfinite(x) ? fabs(x - r) : INFINITY;
    if (dev > s->max_dev) s->max_dev = dev;
    if (!(dev <= abs_si + s->reltol * fabs(r))) {
      if (!s->nfail) s->t_first_fail = bd_unit_from_si(ut, bd_csv_at(ref, i, ft));
      s->nfail++;
      if (dev > worst_fail_dev) {
        worst_fail_dev = dev;
        worst_fail = i;
      }
    }
    if (dev > worst_dev) {
      worst_dev = dev;
      worst = i;
    }
  }
  s->max_dev /= u->scale;
  if (s->npoints == 0) { /* no reference time inside the result's range */
    s->status = BD_COMPARE_FAIL;
    return;
  }
  s->status = s->nfail ? BD_COMPARE_FAIL : BD_COMPARE_PASS;
  const int i = worst_fail >= 0 ? worst_fail : worst;
  const double r = bd_csv_at(ref, i, s->ref_col), x = interp(res, s->res_col, &al[i]);
  s->t = bd_unit_from_si(ut, bd_csv_at(ref, i, ft));
  s->ref = bd_unit_from_si(u, r);
  s->res = isfinite(x) ? bd_unit_from_si(u, x) : x;
  s->dev = isfinite(x) ? fabs(x - r) / u->scale : INFINITY;
  s->tol = (abs_si + s->reltol * fabs(r)) / u->scale;
}

static int add_extra(bd_compare *c, const char *h) {
  char **n = realloc(c->extra, sizeof *n * (size_t)(c->nextra + 1));
  if (!n) return -1;
  c->extra = n;
  if (!(c->extra[c->nextra] = strdup(h))) return -1;
  c->nextra++;
  return 0;
}

bd_compare *bd_compare_tables(const bd_csv *res, const bd_csv *ref, const bd_compare_opts *o,
                              bd_err *e) {
  static const bd_compare_opts none = {0};
  if (!o) o = &none;
  align *al = NULL;
  int *matched = NULL, rt = -1, ft = -1, nrefsig = 0;
  const bd_unit *ut = NULL;
  bd_compare *c = calloc(1, sizeof *c);
  if (!c) goto oom;
  c->result_file = strdup(res->file);
  c->reference_file = strdup(ref->file);
  if (!c->result_file || !c->reference_file) goto oom;
  if ((rt = time_column(res, e)) < 0 || (ft = time_column(ref, e)) < 0) goto fail;
  ut = &ref->unit[ft];
  c->time_unit = ref->has_unit[ft] ? unit_text(ref, ft) : strdup("s");
  if (!c->time_unit) goto oom;
  c->npoints = ref->nrows;
  c->ref_t0 = bd_unit_from_si(ut, bd_csv_at(ref, 0, ft));
  c->ref_t1 = bd_unit_from_si(ut, bd_csv_at(ref, ref->nrows - 1, ft));
  c->res_t0 = bd_unit_from_si(ut, bd_csv_at(res, 0, rt));
  c->res_t1 = bd_unit_from_si(ut, bd_csv_at(res, res->nrows - 1, rt));

  c->sig = calloc((size_t)ref->ncols, sizeof *c->sig);
  matched = calloc((size_t)o->nsignals + 1, sizeof *matched);
  al = calloc((size_t)ref->nrows, sizeof *al);
  if (!c->sig || !matched || !al) goto oom;
  align_times(res, rt, ref, ft, al);
  for (int i = 0; i < ref->nrows; i++) {
    if (al[i].inside) continue;
    if (!c->noutside) c->t_outside = bd_unit_from_si(ut, bd_csv_at(ref, i, ft));
    c->noutside++;
  }

  for (int col = 0; col < ref->ncols; col++) {
    if (col == ft) continue;
    nrefsig++;
    const char *name = ref->name[col];
    if (find_signal(ref, name, ft, e) == -2) goto fail;
    if (o->nsignals > 0) {
      int sel = 0;
      for (int k = 0; k < o->nsignals; k++)
        if (bd_compare_glob(o->signals[k], name)) sel = matched[k] = 1;
      if (!sel) {
        c->nskipped++;
        continue;
      }
    }
    if (bd_csv_check_numeric(ref, col, e)) goto fail;
    bd_compare_signal *s = &c->sig[c->nsig++];
    s->ref_col = col;
    s->name = strdup(name);
    s->unit = unit_text(ref, col);
    if (!s->name || !s->unit) goto oom;
    s->rule = o->tol ? bd_compare_tol_find(o->tol, name) : NULL;
    s->abstol = s->rule ? s->rule->abstol : o->tol ? o->tol->abstol : BD_COMPARE_ABSTOL;
    s->reltol = s->rule ? s->rule->reltol : o->tol ? o->tol->reltol : BD_COMPARE_RELTOL;
    s->res_col = find_signal(res, name, rt, e);
    if (s->res_col == -2) goto fail;
    s->result_unit = s->res_col >= 0 ? unit_text(res, s->res_col) : strdup("");
    if (!s->result_unit) goto oom;
    if (s->res_col < 0) {
      s->status = BD_COMPARE_MISSING;
      continue;
    }
    if (!bd_unit_same_dim(&ref->unit[col], &res->unit[s->res_col])) {
      s->status = BD_COMPARE_UNIT;
      continue;
    }
    /* NaN and Inf results fail their points; text that is no number is a broken file */
    const bd_csv_bad *bad = &res->bad[s->res_col];
    if (bad->row && bad->kind != 3 && bd_csv_check_numeric(res, s->res_col, e)) goto fail;
    compare_signal(s, res, ref, ft, al);
  }
  if (nrefsig == 0) {
    bd_err_set(e, ref->file, ref->header_line, "no signal columns besides time");
    goto fail;
  }
  for (int k = 0; k < o->nsignals; k++)
    if (!matched[k]) {
      bd_err_set(e, ref->file, 0, "signal pattern '%s' matches no signal of the reference",
                 o->signals[k]);
      goto fail;
    }

  for (int col = 0; col < res->ncols; col++)
    if (col != rt && find_signal(ref, res->name[col], ft, NULL) < 0 &&
        add_extra(c, res->header[col]))
      goto oom;
  for (int i = 0; i < c->nsig; i++) {
    if (c->sig[i].status == BD_COMPARE_PASS)
      c->npass++;
    else
      c->nfail++;
  }
  c->pass = c->nfail == 0 && c->noutside == 0;
  free(al);
  free(matched);
  return c;
oom:
  bd_err_set(e, NULL, 0, "out of memory");
fail:
  free(al);
  free(matched);
  bd_compare_free(c);
  return NULL;
}

bd_compare *bd_compare_files(const char *result, const char *reference, const bd_compare_opts *o,
                             bd_err *e) {
  bd_csv *res = bd_csv_read(result, e), *ref = res ? bd_csv_read(reference, e) : NULL;
  bd_compare *c = ref ? bd_compare_tables(res, ref, o, e) : NULL;
  bd_csv_free(res);
  bd_csv_free(ref);
  return c;
}

int bd_compare_rule_used(const bd_compare *c, const bd_compare_rule *r) {
  for (int i = 0; i < c->nsig; i++)
    if (bd_compare_glob(r->pattern, c->sig[i].name)) return 1;
  return 0;
}

/* ---- report ---- */

/* Significant digits that show a deviation dev between values of magnitude like v. */
static int digits(double v, double w, double dev) {
  double m = fmax(fabs(v), fabs(w));
  if (!(dev > 0) || !isfinite(dev) || !isfinite(m) || m == 0) return 7;
  int d = (int)ceil(log10(m / dev)) + 2;
  return d < 7 ? 7 : d > 17 ? 17 : d;
}

static void label(char *buf, size_t n, const char *name, const char *unit) {
  if (*unit)
    snprintf(buf, n, "%s [%s]", name, unit);
  else
    snprintf(buf, n, "%s", name);
}

void bd_compare_print(FILE *f, const bd_compare *c, int flags) {
  char lab[512];
  int w = 0;
  for (int i = 0; i < c->nsig; i++) {
    label(lab, sizeof lab, c->sig[i].name, c->sig[i].unit);
    int l = (int)strlen(lab);
    if (l > w && l <= 40) w = l;
  }
  const char *tu = c->time_unit;
  for (int i = 0; i < c->nsig; i++) {
    const bd_compare_signal *s = &c->sig[i];
    if (s->status == BD_COMPARE_PASS && (flags & BD_COMPARE_PRINT_FAILED)) continue;
    label(lab, sizeof lab, s->name, s->unit);
    fprintf(f, "%s  %-*s  ", s->status == BD_COMPARE_PASS ? "PASS" : "FAIL", w, lab);
    if (s->status == BD_COMPARE_MISSING) {
      fprintf(f, "missing from the result\n");
    } else if (s->status == BD_COMPARE_UNIT) {
      fprintf(f, "unit mismatch: the result has %s%s%s, not convertible to %s%s%s\n",
              *s->result_unit ? "[" : "", *s->result_unit ? s->result_unit : "no unit",
              *s->result_unit ? "]" : "", *s->unit ? "[" : "", *s->unit ? s->unit : "no unit",
              *s->unit ? "]" : "");
    } else if (s->npoints == 0) {
      fprintf(f, "not compared: no reference time is inside the result's time range\n");
    } else {
      int d = digits(s->ref, s->res, s->dev);
      fprintf(f, "worst |dev| %.3g at t=%.10g %s: ref=%.*g result=%.*g tol=%.3g", s->dev, s->t,
              tu, d, s->ref, d, s->res, s->tol);
      if (s->nfail)
        fprintf(f, " (%d of %d points fail, first at t=%.10g %s)", s->nfail, s->npoints,
                s->t_first_fail, tu);
      fputc('\n', f);
    }
  }
  if (c->noutside)
    fprintf(f, "FAIL  time [%s]: the result covers t=%.10g..%.10g, the reference t=%.10g..%.10g: "
               "%d of %d reference points outside (first at t=%.10g)\n",
            tu, c->res_t0, c->res_t1, c->ref_t0, c->ref_t1, c->noutside, c->npoints,
            c->t_outside);
  if (c->nextra) {
    fprintf(f, "not compared (only in the result):");
    for (int i = 0; i < c->nextra; i++) fprintf(f, "%s %s", i ? "," : "", c->extra[i]);
    fputc('\n', f);
  }
  if (c->nskipped)
    fprintf(f, "not selected: %d reference signal%s\n", c->nskipped, c->nskipped == 1 ? "" : "s");
  fprintf(f, "%d signal%s: %d passed, %d failed", c->nsig, c->nsig == 1 ? "" : "s", c->npass,
          c->nfail);
  if (c->noutside) fprintf(f, "; the result does not cover the reference's time range");
  fputc('\n', f);
}
