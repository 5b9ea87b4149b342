/* pr_diag_report.c: the report of `alphasim diagnose`: tables before and after, the effects
 * added and rejected, validation, the JSON document (doc/diagnose.md), and the pictures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pl_gnuplot.h"
#include "pr_json.h"
#include "pr_diag_int.h"

static const char *const mode_names[PR_DIAG_NMODE] = {"idle", "cruise", "acceleration",
                                                      "deceleration"};
static const char *const band_names[PR_DIAG_NBAND] = {"stopped", "0-20 mph", "20-40 mph",
                                                      "40-60 mph", "60+ mph"};

/* ---- text ------------------------------------------------------------------------------------ */

static void phase_table(FILE *f, const pr_diag_state *b, const pr_diag_state *a) {
  fprintf(f, "| test | phase | distance [mi] | measured [g] | before [g] | error | RMSE [g/s] "
             "| after [g] | error | RMSE [g/s] |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < b->nphase; i++) {
    const pr_diag_err *x = &b->phase[i].err, *y = &a->phase[i].err;
    fprintf(f, "| %s | %s | %.3f | %.1f | %.1f | %+.1f %% | %.3f | %.1f | %+.1f %% | %.3f |\n",
            b->phase[i].file, b->phase[i].name, x->dist_mi, x->meas_g, x->sim_g, x->error_pct,
            x->rmse_gps, y->sim_g, y->error_pct, y->rmse_gps);
  }
  fprintf(f, "| **all** | | %.3f | %.1f | %.1f | **%+.1f %%** | %.3f | %.1f | **%+.1f %%** | "
             "%.3f |\n\n",
          b->total.dist_mi, b->total.meas_g, b->total.sim_g, b->total.error_pct,
          b->total.rmse_gps, a->total.sim_g, a->total.error_pct, a->total.rmse_gps);
  if (b->has_ftp)
    fprintf(f, "FTP-75 composite (bags 1-3, 40 CFR 1066.605 weights): measured %.3f g/mi, "
               "before %.3f g/mi (%+.1f %%), after %.3f g/mi (%+.1f %%).\n\n",
            b->ftp_meas_gpm, b->ftp_sim_gpm, b->ftp_error_pct, a->ftp_sim_gpm, a->ftp_error_pct);
}

static void cell_table(FILE *f, const char *what, const char *const *names, int n,
                       const pr_diag_cell *b, const pr_diag_cell *a, double ss_total) {
  fprintf(f, "| %s | time [s] | measured [g] | before [g] | before - measured [g] | share of "
             "the residual | after [g] | after - measured [g] | share after |\n"
             "|---|---|---|---|---|---|---|---|---|\n", what);
  for (int i = 0; i < n; i++)
    fprintf(f, "| %s | %.0f | %.1f | %.1f | %+.1f | %.1f %% | %.1f | %+.1f | %.1f %% |\n",
            names[i], b[i].time_s, b[i].meas_g, b[i].sim_g, b[i].sim_g - b[i].meas_g,
            ss_total > 0 ? 100 * b[i].ss / ss_total : 0, a[i].sim_g, a[i].sim_g - a[i].meas_g,
            ss_total > 0 ? 100 * a[i].ss / ss_total : 0);
  fprintf(f, "\n");
}

static void where(FILE *f, const pr_diag_state *b, const pr_diag_state *a) {
  fprintf(f, "Where the residual sits (1-s samples by the measured driving mode and speed; "
             "shares are of the before-residual's sum of squares):\n\n");
  cell_table(f, "mode", mode_names, PR_DIAG_NMODE, b->mode, a->mode, b->total.ss);
  cell_table(f, "speed", band_names, PR_DIAG_NBAND, b->band, a->band, b->total.ss);
  fprintf(f, "Fuel cut while moving: measured %.0f s, before %.0f s, after %.0f s.\n\n",
          b->cut_meas_s, b->cut_sim_s, a->cut_sim_s);
  if (!isnan(b->w_rmse_rpm))
    fprintf(f, "Engine speed against the measured: RMSE before %.0f rpm, after %.0f rpm.\n\n",
            b->w_rmse_rpm, a->w_rmse_rpm);
  if (!isnan(b->gear_pct))
    fprintf(f, "Gear while moving: the measured one %.1f %% of the time before, %.1f %% "
               "after.\n\n", b->gear_pct, a->gear_pct);
}

static void params_text(FILE *f, const pr_diag_effect *x) {
  for (int p = 0; p < x->fx->nparam; p++) {
    const pr_fx_param *q = &x->fx->param[p];
    if (!(x->cal & (1u << p))) continue;
    const double v = fabs(x->v[p]) < 1e-9 * q->step ? 0 : x->v[p] / q->scale;
    fprintf(f, "%s%s %.4g%s%s", p ? ", " : "", q->name, v, q->unit[0] ? " " : "", q->unit);
    if (x->at_bound & (1u << p))
      fprintf(f, " (at its bound %.4g..%.4g)", x->lo[p] / q->scale, x->hi[p] / q->scale);
  }
}

void pr_diag_print(FILE *f, const pr_diag_opts *o, const pr_diag_result *r) {
  fprintf(f, "alphasim diagnose: %s against", o->vehicle);
  for (int i = 0; i < r->nfiles; i++)
    fprintf(f, "%s %s (fuel meter %.2f s late, %.1f s average)", i ? "," : "", r->file[i],
            r->lag_s[i], r->window_s[i]);
  fprintf(f, "\n%ld simulations in %.1f s; noise level of the fuel rate %.3f g/s\n", r->sims,
          r->wall_s, r->noise_gps);
  if (r->nspike)
    fprintf(f, "isolated spikes in the measured fuel (kept in every figure): %s\n", r->spikes);
  fprintf(f, "\n## Before and after\n\n");
  phase_table(f, &r->before, &r->after);
  where(f, &r->before, &r->after);
  fprintf(f, "## Effects added (in order)\n\n");
  if (!r->nadded) fprintf(f, "None: nothing explains a significant share of the residual.\n");
  for (int i = 0; i < r->nadded; i++) {
    const pr_diag_effect *x = &r->added[i];
    fprintf(f, "%d. **%s** (%s): ", i + 1, x->fx->name, x->fx->mechanism);
    params_text(f, x);
    fprintf(f, "; explains %.1f %% of the before-residual, fuel %+.2f %%, BIC %+.1f (probe "
               "'%s')\n", x->explained_pct, x->d_fuel_pct, x->dbic, x->variant);
  }
  fprintf(f, "\n## Not added\n\n");
  for (int i = 0; i < r->nrejected; i++)
    fprintf(f, "- %s: %s\n", r->rejected[i].fx->name, r->rejected[i].why);
  fprintf(f, "\nUnexplained: %.1f %% of the before-residual's sum of squares remains (RMSE %.3f "
             "-> %.3f g/s; the noise alone would leave about %.3f g/s).\n",
          r->unexplained_pct, r->before.total.rmse_gps, r->after.total.rmse_gps, r->noise_gps);
  if (r->nval) {
    fprintf(f, "\n## Validation (the updated model unchanged)\n\n");
    phase_table(f, &r->val_before, &r->val_after);
    where(f, &r->val_before, &r->val_after);
  }
}

/* ---- JSON ------------------------------------------------------------------------------------ */


static void jerr(FILE *f, const pr_diag_err *e) {
  fprintf(f, "\"measured_g\": ");
  pr_json_num(f, e->meas_g);
  fprintf(f, ", \"simulated_g\": ");
  pr_json_num(f, e->sim_g);
  fprintf(f, ", \"distance_mi\": ");
  pr_json_num(f, e->dist_mi);
  fprintf(f, ", \"fuel_error_pct\": ");
  pr_json_num(f, e->error_pct);
  fprintf(f, ", \"fuel_rmse_gps\": ");
  pr_json_num(f, e->rmse_gps);
  fprintf(f, ", \"samples\": %ld", e->n);
}

static void jcells(FILE *f, const char *key, const char *const *names, int n,
                   const pr_diag_cell *c) {
  fprintf(f, ", \"%s\": [", key);
  for (int i = 0; i < n; i++) {
    fprintf(f, "%s{\"name\": ", i ? ", " : "");
    pr_json_str(f, names[i]);
    fprintf(f, ", \"time_s\": ");
    pr_json_num(f, c[i].time_s);
    fprintf(f, ", \"measured_g\": ");
    pr_json_num(f, c[i].meas_g);
    fprintf(f, ", \"simulated_g\": ");
    pr_json_num(f, c[i].sim_g);
    fprintf(f, ", \"ss\": ");
    pr_json_num(f, c[i].ss);
    fprintf(f, "}");
  }
  fprintf(f, "]");
}

static void jstate(FILE *f, const pr_diag_state *s) {
  fprintf(f, "{\"fuel_error_pct\": ");
  pr_json_num(f, s->total.error_pct);
  fprintf(f, ", \"fuel_rmse_gps\": ");
  pr_json_num(f, s->total.rmse_gps);
  fprintf(f, ", \"total\": {");
  jerr(f, &s->total);
  fprintf(f, "}, \"phases\": [");
  for (int i = 0; i < s->nphase; i++) {
    fprintf(f, "%s{\"test\": ", i ? ", " : "");
    pr_json_str(f, s->phase[i].file);
    fprintf(f, ", \"phase\": ");
    pr_json_str(f, s->phase[i].name);
    fprintf(f, ", ");
    jerr(f, &s->phase[i].err);
    fprintf(f, "}");
  }
  fprintf(f, "]");
  jcells(f, "modes", mode_names, PR_DIAG_NMODE, s->mode);
  jcells(f, "speed_bands", band_names, PR_DIAG_NBAND, s->band);
  fprintf(f, ", \"fuel_cut_s\": {\"measured\": ");
  pr_json_num(f, s->cut_meas_s);
  fprintf(f, ", \"simulated\": ");
  pr_json_num(f, s->cut_sim_s);
  fprintf(f, "}, \"engine_speed_rmse_rpm\": ");
  pr_json_num(f, s->w_rmse_rpm);
  fprintf(f, ", \"gear_agreement_pct\": ");
  pr_json_num(f, s->gear_pct);
  fprintf(f, ", \"ftp_composite\": ");
  if (s->has_ftp) {
    fprintf(f, "{\"measured_g_per_mi\": ");
    pr_json_num(f, s->ftp_meas_gpm);
    fprintf(f, ", \"simulated_g_per_mi\": ");
    pr_json_num(f, s->ftp_sim_gpm);
    fprintf(f, ", \"fuel_error_pct\": ");
    pr_json_num(f, s->ftp_error_pct);
    fprintf(f, "}");
  } else {
    fprintf(f, "null");
  }
  fprintf(f, "}");
}

static void jeffect(FILE *f, const pr_diag_effect *x, int added) {
  fprintf(f, "{\"effect\": ");
  pr_json_str(f, x->fx->name);
  if (added) {
    fprintf(f, ", \"params\": {");
    int first = 1;
    for (int p = 0; p < x->fx->nparam; p++) {
      if (!(x->cal & (1u << p))) continue;
      fprintf(f, "%s", first ? "" : ", ");
      pr_json_str(f, x->fx->param[p].name);
      fprintf(f, ": ");
      pr_json_num(f, fabs(x->v[p]) < 1e-9 * x->fx->param[p].step ? 0 : x->v[p] / x->fx->param[p].scale);
      first = 0;
    }
    fprintf(f, "}, \"units\": {");
    first = 1;
    for (int p = 0; p < x->fx->nparam; p++) {
      if (!(x->cal & (1u << p))) continue;
      fprintf(f, "%s", first ? "" : ", ");
      pr_json_str(f, x->fx->param[p].name);
      fprintf(f, ": ");
      pr_json_str(f, x->fx->param[p].unit);
      first = 0;
    }
    fprintf(f, "}, \"at_bound\": [");
    first = 1;
    for (int p = 0; p < x->fx->nparam; p++)
      if (x->at_bound & (1u << p)) {
        fprintf(f, "%s", first ? "" : ", ");
        pr_json_str(f, x->fx->param[p].name);
        first = 0;
      }
    fprintf(f, "], \"explained_pct\": ");
    pr_json_num(f, x->explained_pct);
    fprintf(f, ", \"fuel_change_pct\": ");
    pr_json_num(f, x->d_fuel_pct);
    fprintf(f, ", \"bic_change\": ");
    pr_json_num(f, x->dbic);
    fprintf(f, ", \"probe\": ");
    pr_json_str(f, x->variant);
  } else {
    fprintf(f, ", \"reason\": ");
    pr_json_str(f, x->why);
  }
  fprintf(f, "}");
}

void pr_diag_json(FILE *f, const pr_diag_opts *o, const pr_diag_result *r, const char *diagram) {
  fprintf(f, "{\"vehicle\": ");
  pr_json_str(f, o->vehicle);
  fprintf(f, ", \"tests\": [");
  for (int i = 0; i < r->nfiles; i++) {
    fprintf(f, "%s{\"file\": ", i ? ", " : "");
    pr_json_str(f, r->file[i]);
    fprintf(f, ", \"meter_lag_s\": ");
    pr_json_num(f, r->lag_s[i]);
    fprintf(f, ", \"meter_window_s\": ");
    pr_json_num(f, r->window_s[i]);
    fprintf(f, "}");
  }
  fprintf(f, "], \"noise_gps\": ");
  pr_json_num(f, r->noise_gps);
  fprintf(f, ", \"spikes\": ");
  pr_json_str(f, r->spikes);
  fprintf(f, ",\n \"before\": ");
  jstate(f, &r->before);
  fprintf(f, ",\n \"after\": ");
  jstate(f, &r->after);
  fprintf(f, ",\n \"added\": [");
  for (int i = 0; i < r->nadded; i++) {
    fprintf(f, "%s", i ? ", " : "");
    jeffect(f, &r->added[i], 1);
  }
  fprintf(f, "],\n \"rejected\": [");
  for (int i = 0; i < r->nrejected; i++) {
    fprintf(f, "%s", i ? ", " : "");
    jeffect(f, &r->rejected[i], 0);
  }
  fprintf(f, "],\n \"unexplained_pct\": ");
  pr_json_num(f, r->unexplained_pct);
  fprintf(f, ",\n \"validation\": ");
  if (r->nval) {
    fprintf(f, "{\"before\": ");
    jstate(f, &r->val_before);
    fprintf(f, ", \"after\": ");
    jstate(f, &r->val_after);
    fprintf(f, "}");
  } else {
    fprintf(f, "null");
  }
  fprintf(f, ",\n \"diagram\": ");
  if (diagram)
    pr_json_str(f, diagram);
  else
    fprintf(f, "null");
  fprintf(f, ", \"simulations\": %ld}\n", r->sims);
}

/* ---- pictures -------------------------------------------------------------------------------- */

static int plot_file(const dg_file *f, const char *dir, bd_err *e) {
  char stem[128], out[4300];
  snprintf(stem, sizeof stem, "%s", f->name);
  char *dot = strrchr(stem, '.');
  if (dot && dot != stem) *dot = '\0'; /* 61811011_Test_Data.txt -> 61811011_Test_Data */
  snprintf(out, sizeof out, "%s/%s_diagnose.png", dir, stem);
  pl_plot *p = pl_open(out, 1400, 1200, e);
  if (!p) return -1;
  char path[4096], q[4200];
  FILE *d = pl_data(p, "diag.dat", path, sizeof path, e);
  if (!d) {
    pl_close(p);
    return -1;
  }
  fprintf(d, "# t_s meas_gps before_gps after_gps res_before res_after cum_meas cum_before "
             "cum_after\n");
  double cm = 0, cb = 0, ca = 0;
  for (long i = 0; i < f->m.n; i++) {
    const double m = 1e3 * f->m.fuel[i], b = f->before[i], a = f->after[i];
    if (isnan(b) || isnan(a)) {
      fprintf(d, "\n");
      continue;
    }
    if (i > 0 && !isnan(f->before[i - 1]) && !isnan(f->after[i - 1])) {
      const double dt = f->m.t[i] - f->m.t[i - 1];
      cm += 0.5 * dt * (m + 1e3 * f->m.fuel[i - 1]);
      cb += 0.5 * dt * (b + f->before[i - 1]);
      ca += 0.5 * dt * (a + f->after[i - 1]);
    }
    fprintf(d, "%g %g %g %g %g %g %g %g %g\n", f->m.t[i], m, b, a, m - b, m - a, cm, cb, ca);
  }
  const int bad = ferror(d);
  if (fclose(d) != 0 || bad) {
    pl_close(p);
    return bd_err_set(e, out, 0, "cannot write the plot data");
  }
  pl_quoted(path, q, sizeof q);
  char title[300];
  snprintf(title, sizeof title, "%s: measured fuel against the model before and after diagnose",
           f->name);
  char qt[700];
  pl_quoted(title, qt, sizeof qt);
  pl_cmd(p, "set multiplot layout 3,1 title %s\nset grid\nset key top right\n", qt);
  pl_cmd(p, "set ylabel 'fuel rate [g/s]'\nplot %s u 1:2 w l lw 2 lc rgb '#202020' t "
            "'measured', '' u 1:3 w l lw 1 lc rgb '#d04040' t 'before', '' u 1:4 w l lw 1 lc "
            "rgb '#2060c0' t 'after'\n", q);
  pl_cmd(p, "set ylabel 'residual, measured - model [g/s]'\nplot %s u 1:5 w l lw 1 lc rgb "
            "'#d04040' t 'before', '' u 1:6 w l lw 1 lc rgb '#2060c0' t 'after'\n", q);
  pl_cmd(p, "set xlabel 'time in the test [s]'\nset ylabel 'cumulative fuel [g]'\nset key top "
            "left\nplot %s u 1:7 w l lw 2 lc rgb '#202020' t 'measured', '' u 1:8 w l lw 1 lc "
            "rgb '#d04040' t 'before', '' u 1:9 w l lw 1 lc rgb '#2060c0' t 'after'\n", q);
  pl_cmd(p, "unset multiplot\n");
  const int rc = pl_run(p, e);
  pl_close(p);
  return rc;
}

int pr_diag_plots(pr_diag *D, const char *dir, bd_err *e) {
  for (int k = 0; k < D->nf; k++)
    if (plot_file(&D->f[k], dir, e)) return -1;
  return 0;
}
