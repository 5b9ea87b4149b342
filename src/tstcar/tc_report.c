/* tc_report.c: alphasim tstcar's output: the JSON rows, the text table with the measured
 * values, and the error distribution (median and P90 of |error|) by transmission and drive. */
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "tc.h"
#include "pr_json.h"


void tc_report_json(FILE *f, const tc_rows *rows, const tc_result *res) {
  fputs("{\"rows\": [", f);
  for (int i = 0; i < rows->n; i++) {
    const tc_result *q = &res[i];
    fprintf(f, "%s\n  {\"row\": %d, \"ftp_co2_g_per_mi\": ", i ? "," : "", rows->r[i].row);
    pr_json_num(f, q->ok ? q->ftp : NAN);
    fputs(", \"hwy_co2_g_per_mi\": ", f);
    pr_json_num(f, q->ok ? q->hwy : NAN);
    fputs(", \"combined_co2_g_per_mi\": ", f);
    pr_json_num(f, q->ok ? q->comb : NAN);
    fputs(", \"error\": ", f);
    if (q->ok)
      fputs("null", f);
    else
      pr_json_str(f, q->msg);
    fputc('}', f);
  }
  fputs("\n]}\n", f);
}

int tc_error_stats(const tc_rows *rows, const tc_result *res, const char *trans,
                   const char *drive, double *med, double *p90) {
  *med = *p90 = NAN;
  double *a = malloc(sizeof(double) * (size_t)(rows->n ? rows->n : 1));
  if (!a) return 0;
  size_t n = 0;
  for (int i = 0; i < rows->n; i++) {
    if (!res[i].ok || !isfinite(res[i].err_pct)) continue;
    if (trans && strcmp(rows->r[i].trans, trans)) continue;
    if (drive && strcmp(rows->r[i].drive, drive)) continue;
    a[n++] = fabs(res[i].err_pct);
  }
  if (n) {
    gsl_sort(a, 1, n);
    *med = gsl_stats_median_from_sorted_data(a, 1, n);
    *p90 = gsl_stats_quantile_from_sorted_data(a, 1, n, 0.9);
  }
  free(a);
  return (int)n;
}

static const char *kind_name(tc_kind k) {
  switch (k) {
    case TC_AT: return "AT";
    case TC_CVT: return "CVT";
    case TC_MT: return "MT";
    case TC_DCT: return "DCT";
  }
  return "?";
}

/* The distinct values of a text column (trans or drive) in order of first appearance. */
static int distinct(const tc_rows *rows, int drive, const char **out, int max) {
  int n = 0;
  for (int i = 0; i < rows->n; i++) {
    const char *v = drive ? rows->r[i].drive : rows->r[i].trans;
    if (!*v) continue;
    int seen = 0;
    for (int j = 0; j < n && !seen; j++) seen = !strcmp(out[j], v);
    if (!seen && n < max) out[n++] = v;
  }
  return n;
}

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

static void stats_line(FILE *f, const char *what, const tc_rows *rows, const tc_result *res,
                       const char *trans, const char *drive) {
  double med, p90;
  const int n = tc_error_stats(rows, res, trans, drive, &med, &p90);
  fprintf(f, "  %-22s %5d %10.2f %10.2f\n", what, n, med, p90);
}

void tc_report_text(FILE *f, const tc_rows *rows, const tc_result *res) {
  fprintf(f, "%4s  %-32s %-4s %-5s %-16s %6s  %8s %8s %8s", "row", "vehicle", "tx", "drive",
          "engine", "scale", "FTP", "HWY", "comb");
  if (rows->has_measured) fprintf(f, "  %8s %8s %8s %7s", "FTP_m", "HWY_m", "comb_m", "err%");
  fputs("\n", f);
  int failed = 0;
  for (int i = 0; i < rows->n; i++) {
    const tc_row *r = &rows->r[i];
    const tc_result *q = &res[i];
    if (!q->ok) {
      failed++;
      fprintf(f, "%4d  %-32.32s error: %s\n", r->row, r->label, q->msg);
      continue;
    }
    char tx[16];
    snprintf(tx, sizeof tx, "%s%d", kind_name(q->spec.kind), q->spec.ngear);
    fprintf(f, "%4d  %-32.32s %-4s %-5s %-16s %6.3f  %8.1f %8.1f %8.1f", r->row, r->label, tx,
            r->drive, q->spec.fam->name, q->spec.scale, q->ftp, q->hwy, q->comb);
    if (rows->has_measured) {
      fprintf(f, "  %8.1f %8.1f %8.1f ", r->ftp_meas, r->hwy_meas, q->meas_comb);
      if (isfinite(q->err_pct))
        fprintf(f, "%+7.2f", q->err_pct);
      else
        fprintf(f, "%7s", "n/a");
    }
    fputs("\n", f);
  }
  fprintf(f, "\n%d rows, %d simulated, %d failed\n", rows->n, rows->n - failed, failed);
  if (!rows->has_measured) return;
  fprintf(f, "\n|combined CO2 error| [%%] (0.55 FTP + 0.45 HWY, simulated against measured)\n");
  fprintf(f, "  %-22s %5s %10s %10s\n", "rows", "n", "median", "P90");
  stats_line(f, "all", rows, res, NULL, NULL);
  const char *v[64];
  for (int drive = 0; drive < 2; drive++) {
    const int n = distinct(rows, drive, v, 64);
    qsort(v, (size_t)n, sizeof v[0], cmp_str);
    for (int j = 0; j < n; j++) {
      char what[64];
      snprintf(what, sizeof what, "%s %s", drive ? "drive" : "trans", v[j]);
      stats_line(f, what, rows, res, drive ? NULL : v[j], drive ? v[j] : NULL);
    }
  }
}
