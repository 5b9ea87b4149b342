/* pr_diag_fit.c: the loop of `alphasim diagnose`: signatures of the library's effects on the
 * residual, linear ranking, bounded calibration (GSL nonlinear least squares), significance
 * against the noise, consistency over the test, and adding the winner. */
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include "pr_diag_int.h"

/* Acceptance (doc/diagnose.md, "Significance"): an effect is added when, calibrated, it lowers
 * the Bayesian information criterion of the fit-space residual by more than DG_BIC (Kass and
 * Raftery 1995 call a difference above 10 "very strong" evidence; twice that, because the
 * residual's structure is not only noise: on synthetic tests whose answer is known, effects
 * that were not there reached -10 to -16 on what the replay leaves), with the sample count
 * deflated for the residual's autocorrelation, explains at least DG_MIN_SHARE of the current
 * residual's sum of squares, and explains it consistently over the test (below). */
#define DG_BIC 20.0
#define DG_MIN_SHARE 0.05
/* ... and changes the total fuel by at least DG_MIN_FUEL % unless it explains DG_BIG_SHARE
 * (a small change of a total is within what the replay itself leaves: 0.0 to 0.9 % on the
 * Camry's own simulated tests). */
#define DG_MIN_FUEL 0.5
#define DG_BIG_SHARE 0.3
/* ... and its amplitude is at least DG_MIN_AMP times the parameter's meaningful step
 * (pr_effect.c: cold start 4 % at the start, 40 W, 20 kg, 0.04 % grade, 10 rpm, ...). */
#define DG_MIN_AMP 2.0
/* Consistency: the effect's amplitude fitted on each third of the samples (thirds holding at
 * least DG_SEG_MIN of its signature) must agree with the whole's within the noise (chi-square
 * at p = 0.001) or within DG_SEG_TOL of it. */
#define DG_SEG 3
#define DG_SEG_MIN 0.1
#define DG_SEG_TOL 0.7
/* Two accepted candidates are a close call when the second's criterion is within this
 * fraction of the first's (both negative). */
#define DG_CLOSE 0.7
/* Candidates re-simulated for a close call (the best by the quick model's criterion), their
 * traces learnt as the model before was. */
#define DG_CLOSE_N 4
/* A load effect's amplitude is corrected after re-simulation when the fuel it changes
 * differs from the calibration's by more than this fraction. */
#define DG_AMP_TOL 0.1
/* Candidates calibrated per round (ranked by the linear fit of their probes): at most DG_TOP,
 * those within DG_TOP_FRAC of the best's linear fit and able to pass the criterion if their
 * calibration explained DG_CAL_GAIN times what the probe's linear fit does. */
#define DG_TOP 4
#define DG_TOP_FRAC 0.3
#define DG_CAL_GAIN 3.0
/* From the second effect on, each candidate is judged with the amplitudes of the effects
 * already added refitted with it (bounded linear least squares on their changes): the first
 * effect of two that act in the same places takes some of the second's share, which the
 * second alone then cannot show. An amplitude moves by at most these factors. */
#define DG_REFIT_LO 0.25
#define DG_REFIT_HI 2.0
/* ... and the refit is kept only when it moves one of them by more than this fraction (else
 * the candidate stays as calibrated: its amplitude is not rescaled for a linear gain alone). */
#define DG_REFIT_MIN 0.02
/* Calibration: GSL trust-region Levenberg-Marquardt, at most this many iterations. */
#define DG_CAL_ITER 6

/* ---- evaluations: a diagram text run over every calibration run ------------------------------ */

typedef struct ev {
  char *text;
  size_t len;
  int plain;                    /* the runs follow the measured speed itself */
  int nwatch;
  const char *watch[PR_MAX_WATCH];
  char wbuf[PR_MAX_WATCH][64];
  dg_job *jobs;
  int njobs;
} ev;

static void ev_free(ev *v) {
  for (int j = 0; j < v->njobs; j++) dg_job_free(&v->jobs[j]);
  free(v->jobs);
  free(v->text);
  memset(v, 0, sizeof *v);
}

/* Build the text of the added effects plus extra instances; watch the unwired ones. */
static int ev_make(pr_diag *D, ev *v, const dg_inst *extra, int nextra, bd_err *e) {
  memset(v, 0, sizeof *v);
  dg_inst all[PR_DIAG_MAX_ADDED + PR_MAX_WATCH];
  int n = 0;
  for (int i = 0; i < D->nadded; i++) all[n++] = D->added[i];
  for (int i = 0; i < nextra; i++) {
    all[n] = extra[i];
    if (!extra[i].wired) {
      assert(v->nwatch < PR_MAX_WATCH);
      snprintf(all[n].name, sizeof all[n].name, "px_%d", v->nwatch);
      snprintf(v->wbuf[v->nwatch], sizeof v->wbuf[0], "px_%d.%s", v->nwatch,
               extra[i].fx->out[0].port);
      v->watch[v->nwatch] = v->wbuf[v->nwatch];
      v->nwatch++;
    }
    n++;
  }
  v->text = dg_text(D, all, n, &v->len, e);
  return v->text ? 0 : -1;
}

/* Run evaluations together (their jobs in parallel, on at most threads threads; 0: D->jobs)
 * over the calibration (validation 0) or validation tests. */
static int ev_run(pr_diag *D, ev *evs, int nev, int validation, int threads, bd_err *e) {
  int total = 0;
  for (int i = 0; i < nev; i++) {
    evs[i].jobs = dg_jobs_for(D, validation, evs[i].text, evs[i].len, evs[i].watch,
                              evs[i].nwatch, 0, evs[i].plain, &evs[i].njobs);
    if (!evs[i].jobs) return bd_err_set(e, NULL, 0, "out of memory");
    total += evs[i].njobs;
  }
  dg_job *all = malloc(sizeof *all * (size_t)(total ? total : 1));
  if (!all) return bd_err_set(e, NULL, 0, "out of memory");
  int k = 0;
  for (int i = 0; i < nev; i++)
    for (int j = 0; j < evs[i].njobs; j++) all[k++] = evs[i].jobs[j];
  const int rc = dg_run_n(D, all, total, threads, e);
  k = 0;
  for (int i = 0; i < nev; i++)
    for (int j = 0; j < evs[i].njobs; j++) evs[i].jobs[j] = all[k++];
  free(all);
  return rc;
}

/* The job of file k, run r in v. */
static const dg_job *ev_job(const ev *v, int k, int r) {
  for (int j = 0; j < v->njobs; j++)
    if (v->jobs[j].file == k && v->jobs[j].run == r) return &v->jobs[j];
  return NULL;
}

/* The simulated fuel (w < 0) or probe w's addition on the calibration vector. */
static void ev_gather(const pr_diag *D, const ev *v, int w, double *out) {
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    for (long a = 0; a < f->na; a++) {
      const dg_job *j = ev_job(v, k, f->arun[a]);
      const long i = f->ai[a] - f->m.run[f->arun[a]].i0;
      out[f->off + a] = w < 0 ? j->sim[i] : j->probe[w][i];
    }
  }
}


/* ---- statistics on the calibration vector ---------------------------------------------------- */

/* Sum of squares of the residual of model sim: in the fit space (segment totals, g^2; tmp:
 * scratch, S), and on the measured grid (fuel rate, (g/s)^2) for the reported shares. */
static double ss_of(const pr_diag *D, const double *sim, double *tmp) {
  dg_agg(D, sim, tmp);
  double s = 0;
  for (long i = 0; i < D->S; i++) {
    const double r = D->mseg[i] - tmp[i];
    s += r * r;
  }
  return s;
}

static double ss1_of(const pr_diag *D, const double *sim) {
  double s = 0;
  for (long i = 0; i < D->N; i++) {
    const double r = D->meas[i] - sim[i];
    s += r * r;
  }
  return s;
}

/* Lag-1 autocorrelation of the fit-space residual, clamped to 0..0.95 (tmp: scratch, S). */
static double rho_of(const pr_diag *D, const double *sim, double *tmp) {
  dg_agg(D, sim, tmp);
  double num = 0, den = 0, mean = 0;
  for (long i = 0; i < D->Sseg; i++) mean += D->mseg[i] - tmp[i];
  mean /= (double)D->Sseg;
  for (long i = 0; i < D->Sseg; i++) {
    const double r = D->mseg[i] - tmp[i] - mean;
    den += r * r;
    if (i) num += r * (D->mseg[i - 1] - tmp[i - 1] - mean);
  }
  const double rho = den > 0 ? num / den : 0;
  return rho < 0 ? 0 : rho > 0.95 ? 0.95 : rho;
}

static double n_eff(const pr_diag *D, double rho) { return (double)D->S * (1 - rho) / (1 + rho); }

/* ---- one candidate ------------------------------------------------------------------------------ */

typedef struct cand {
  const pr_effect *fx;
  int var;                      /* best probe */
  double lin_dss;               /* sum of squares the probe's linear fit removes */
  double v0[PR_FX_MAXP];        /* start of the calibration */
  double lo[PR_FX_MAXP], hi[PR_FX_MAXP];
  /* calibrated */
  double v[PR_FX_MAXP];
  double *sim;                  /* model with it, on the calibration vector */
  double ss, dbic, share, d_fuel_pct;
  double refit[PR_DIAG_MAX_ADDED]; /* factors on the added effects' amplitudes fitted with it */
  int nrefit;
  double own_sum;               /* refitted: its own change of the fuel (sum on the vector) */
  int rs;                       /* 1: the added fuel effect shapes.i refitted at another shape */
  int rs_var;                   /* ... the probe variant whose structure it took */
  double rs_v[PR_FX_MAXP];      /* ... its parameters then */
  double *rs_ch;                /* ... its change of the fuel then (N) */
  int ok;
  unsigned at_bound;
  char why[160];
  /* its calibration (possibly on a thread of its own, beside other candidates') */
  int threads;                  /* simulations at once it may run */
  long nsims;                   /* simulations it ran */
  double *tmpS;                 /* scratch, S */
  int rc;                       /* 0, or -1 with err */
  bd_err err;
} cand;

/* A decay energy must show within the test too: its engine work is estimated as the
 * measured fuel times the certification fuel's net heating value (18344 BTU/lbm = 42.67 MJ/kg,
 * data/fuels.csv tier2_cert) times DG_WORK_EFF, an upper figure of a gasoline engine's mean
 * brake efficiency over a cycle (assumption: the default Camry's is 25.5 % over the FTP, 32.4 %
 * over the HWFET and 31.7 % over the US06, `alphasim test`), so that the cap errs towards
 * slower warm-ups. */
#define DG_LHV_J_PER_KG 42.67e6
#define DG_WORK_EFF 0.35

static int bounds(const pr_diag *D, const pr_effect *fx, double *lo, double *hi, bd_err *e) {
  double first = 0, work = 0; /* the longest first run of the calibration tests, s; its work, J */
  for (int k = 0; k < D->nf; k++)
    if (!D->f[k].validation && D->f[k].m.nrun > 0) {
      const pr_meas *m = &D->f[k].m;
      const double d = m->run[0].t1 - m->run[0].t0;
      if (d > first) {
        first = d;
        double fuel = 0; /* kg, trapezoid over the run's samples */
        for (long i = m->run[0].i0 + 1; i <= m->run[0].i1; i++)
          fuel += 0.5 * (m->fuel[i] + m->fuel[i - 1]) * (m->t[i] - m->t[i - 1]);
        work = fuel * DG_LHV_J_PER_KG * DG_WORK_EFF;
      }
    }
  for (int p = 0; p < fx->nparam; p++) {
    if (pr_effect_bounds(D->o.registry, fx, p, &lo[p], &hi[p], e)) return -1;
    const double cap = fx->param[p].in_test == 1 ? 0.5 * first
                       : fx->param[p].in_test == 2 ? 0.5 * work
                                                   : 0;
    if (cap > 0 && hi[p] > cap) hi[p] = lo[p] < cap ? cap : hi[p];
  }
  return 0;
}

static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

/* ---- calibration ---------------------------------------------------------------------------------- */

typedef struct calctx {
  pr_diag *D;
  const pr_effect *fx;
  const pr_fx_var *var;
  const double *cur;            /* the model without the effect (the effect adds to it) */
  const double *plain0;         /* load effects: the model without it on the measured speed */
  double lo[PR_FX_MAXP], hi[PR_FX_MAXP], v[PR_FX_MAXP];
  int np, idx[PR_FX_MAXP];      /* calibrated parameters */
  double *sim;                  /* scratch: model with the effect */
  double *jcache;               /* Jacobian columns (N x np) of the last evaluation */
  double *a0, *a1;              /* scratch in the fit space (S) */
  double best_ss, best_v[PR_FX_MAXP];
  double *best_sim;
  int failed;                   /* a simulation failed (an error) */
  int spent;                    /* the evaluation budget is spent (not an error) */
  cand *k;                      /* the candidate (its simulation count and scratch) */
  bd_err *e;
} calctx;

static double z_to(const calctx *c, int q, double z) {
  const int p = c->idx[q];
  return c->lo[p] + (c->hi[p] - c->lo[p]) / (1 + exp(-z));
}
static double to_z(const calctx *c, int q, double v) {
  const int p = c->idx[q];
  const double m = 1e-3 * (c->hi[p] - c->lo[p]);
  const double u = (clampd(v, c->lo[p] + m, c->hi[p] - m) - c->lo[p]) / (c->hi[p] - c->lo[p]);
  return log(u / (1 - u));
}

/* Model with the effect at parameters th (all of fx's, SI) and, for fuel effects, the
 * Jacobian columns at th + step (into jc, N x np) in the same run. */
static int cal_eval(calctx *c, const double *th, double *sim, double *jc, const double *hstep) {
  pr_diag *D = c->D;
  assert(c->fx->kind == PR_FX_LOAD);
  /* load effects: one evaluation per parameter point, all at once, on the measured speed;
   * what the effect changes there is added to the model (its driver trace was learnt
   * without the effect, under which a loaded vehicle would lag the measured speed) */
  const int npts = 1 + (jc ? c->np : 0);
  ev v[1 + PR_FX_MAXP];
  memset(v, 0, sizeof v);
  int rc = 0;
  for (int q = 0; q < npts && !rc; q++) {
    dg_inst in = {c->fx, "", {0}, c->var->text_param, 1};
    memcpy(in.v, th, sizeof in.v);
    if (q > 0) in.v[c->idx[q - 1]] += hstep[q - 1];
    rc = ev_make(D, &v[q], &in, 1, c->e);
    v[q].plain = 1;
  }
  if (!rc) rc = ev_run(D, v, npts, 0, c->k->threads, c->e);
  for (int q = 0; q < npts; q++) c->k->nsims += v[q].njobs; /* the budget counts runs */
  if (!rc) {
    ev_gather(D, &v[0], -1, sim);
    for (long i = 0; i < D->N; i++) sim[i] += c->cur[i] - c->plain0[i];
    for (int q = 0; jc && q < c->np; q++) {
      double *col = jc + (long)q * D->N;
      ev_gather(D, &v[1 + q], -1, col);
      for (long i = 0; i < D->N; i++) col[i] += c->cur[i] - c->plain0[i];
    }
  }
  for (int q = 0; q < npts; q++) ev_free(&v[q]);
  return rc;
}

static void params_of(const calctx *c, const gsl_vector *x, double *th) {
  memcpy(th, c->v, sizeof(double) * PR_FX_MAXP);
  for (int q = 0; q < c->np; q++) th[c->idx[q]] = z_to(c, q, gsl_vector_get(x, (size_t)q));
}

/* Finite-difference steps: the parameter's meaningful change, inward at the bounds. */
static void steps_of(const calctx *c, const double *th, double *h) {
  for (int q = 0; q < c->np; q++) {
    const int p = c->idx[q];
    double s = c->fx->param[p].step;
    if (th[p] + s > c->hi[p]) s = -s;
    h[q] = s;
  }
}

static void note_best(calctx *c, const double *th, const double *sim) {
  const double ss = ss_of(c->D, sim, c->k->tmpS);
  if (ss < c->best_ss) {
    c->best_ss = ss;
    memcpy(c->best_v, th, sizeof c->best_v);
    memcpy(c->best_sim, sim, sizeof(double) * (size_t)c->D->N);
  }
}

/* The calibration's budget of simulations: the fit space is rough (gears, timers and modes
 * change in steps), where a trust-region method spends many evaluations on rejected steps
 * for little gain; it stops there with the best point seen. */
#define DG_CAL_SIMS 8

static int over_budget(calctx *c) {
  if (c->k->nsims >= DG_CAL_SIMS) c->spent = 1;
  return c->failed || c->spent;
}

static int cal_f(const gsl_vector *x, void *params, gsl_vector *f) {
  calctx *c = params;
  if (over_budget(c)) return GSL_EFAILED;
  double th[PR_FX_MAXP], h[PR_FX_MAXP];
  params_of(c, x, th);
  steps_of(c, th, h);
  if (cal_eval(c, th, c->sim, NULL, h)) {
    c->failed = 1;
    return GSL_EFAILED;
  }
  note_best(c, th, c->sim);
  dg_agg(c->D, c->sim, c->a0);
  for (long i = 0; i < c->D->S; i++) gsl_vector_set(f, (size_t)i, c->D->mseg[i] - c->a0[i]);
  return GSL_SUCCESS;
}

static int cal_df(const gsl_vector *x, void *params, gsl_matrix *J) {
  calctx *c = params;
  if (over_budget(c)) return GSL_EFAILED;
  double th[PR_FX_MAXP], h[PR_FX_MAXP];
  params_of(c, x, th);
  steps_of(c, th, h);
  if (cal_eval(c, th, c->sim, c->jcache, h)) {
    c->failed = 1;
    return GSL_EFAILED;
  }
  note_best(c, th, c->sim);
  const pr_diag *D = c->D;
  dg_agg(D, c->sim, c->a0);
  for (int q = 0; q < c->np; q++) {
    const int p = c->idx[q];
    const double dthdz = (th[p] - c->lo[p]) * (c->hi[p] - th[p]) / (c->hi[p] - c->lo[p]);
    dg_agg(D, c->jcache + (long)q * D->N, c->a1);
    for (long i = 0; i < D->S; i++) {
      /* residual = meas - sim: its derivative is -dsim */
      const double d = -(c->a1[i] - c->a0[i]) / h[q];
      gsl_matrix_set(J, (size_t)i, (size_t)q, d * dthdz);
    }
  }
  return GSL_SUCCESS;
}

static int calibrate_fuel(pr_diag *D, cand *k, const double *cur, bd_err *e);

/* Calibrate candidate k within its bounds from its start; fills k->v, k->sim, k->ss. Fuel
 * effects: calibrate_fuel; load effects: GSL's trust-region Levenberg-Marquardt. */
static int calibrate(pr_diag *D, cand *k, const double *cur, const double *plain0, bd_err *e) {
  if (k->fx->kind == PR_FX_FUEL) return calibrate_fuel(D, k, cur, e);
  const pr_fx_var *var = &k->fx->var[k->var];
  calctx c = {D, k->fx, var, cur, plain0};
  memcpy(c.lo, k->lo, sizeof c.lo);
  memcpy(c.hi, k->hi, sizeof c.hi);
  memcpy(c.v, k->v0, sizeof c.v);
  for (int p = 0; p < k->fx->nparam; p++)
    if (var->cal & (1u << p)) c.idx[c.np++] = p;
  c.e = e;
  c.best_ss = INFINITY;
  c.k = k;
  c.sim = malloc(sizeof(double) * (size_t)D->N);
  c.best_sim = malloc(sizeof(double) * (size_t)D->N);
  c.jcache = malloc(sizeof(double) * (size_t)D->N * (size_t)(c.np ? c.np : 1));
  c.a0 = malloc(sizeof(double) * (size_t)D->S);
  c.a1 = malloc(sizeof(double) * (size_t)D->S);
  k->sim = malloc(sizeof(double) * (size_t)D->N);
  int rc = -1;
  gsl_multifit_nlinear_workspace *w = NULL;
  gsl_vector *x = NULL;
  if (!c.sim || !c.best_sim || !c.jcache || !c.a0 || !c.a1 || !k->sim) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
  prm.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_fdf fdf = {0};
  fdf.f = cal_f;
  fdf.df = cal_df;
  fdf.n = (size_t)D->S;
  fdf.p = (size_t)c.np;
  fdf.params = &c;
  w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, fdf.n, fdf.p);
  x = gsl_vector_alloc(fdf.p);
  if (!w || !x) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  for (int q = 0; q < c.np; q++) gsl_vector_set(x, (size_t)q, to_z(&c, q, c.v[c.idx[q]]));
  int info = 0; /* GSL's error handler is off (calibrate_all) */
  if (gsl_multifit_nlinear_init(x, &fdf, w) == GSL_SUCCESS)
    gsl_multifit_nlinear_driver(DG_CAL_ITER, 1e-2, 1e-6, 1e-3, NULL, NULL, &info, w);
  if (c.failed) goto done;
  if (!isfinite(c.best_ss)) {
    bd_err_set(e, NULL, 0, "calibration of '%s' evaluated nothing", k->fx->name);
    goto done;
  }
  memcpy(k->v, c.best_v, sizeof k->v);
  memcpy(k->sim, c.best_sim, sizeof(double) * (size_t)D->N);
  k->ss = c.best_ss;
  k->at_bound = 0;
  for (int q = 0; q < c.np; q++) {
    const int p = c.idx[q];
    const double m = 0.01 * (k->hi[p] - k->lo[p]);
    if (k->v[p] <= k->lo[p] + m || k->v[p] >= k->hi[p] - m) k->at_bound |= 1u << p;
  }
  rc = 0;
done:
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x);
  free(c.sim);
  free(c.best_sim);
  free(c.jcache);
  free(c.a0);
  free(c.a1);
  return rc;
}

/* ---- calibration of a fuel effect: shapes on a grid, amplitudes by least squares ---------- */

/* Points of a shape grid per term and round (DG_FGRID for one term, DG_FGRID2 each for two),
 * log-spaced over the bounds, then again between the neighbours of the best. */
#define DG_FGRID 14
#define DG_FGRID2 7
#define DG_FROUNDS 2

static void grid(double lo, double hi, int n, double *g) {
  const int lg = lo > 0;
  for (int i = 0; i < n; i++) {
    const double f = n > 1 ? (double)i / (n - 1) : 0.5;
    g[i] = lg ? lo * pow(hi / lo, f) : lo + f * (hi - lo);
  }
}

/* Least squares of r on a s1 + b s2 (fit space) with a, b in [alo, ahi], [blo, bhi]
 * (s2 NULL: one term); the sum of squares left. */
static double ls2(long S, const double *r, const double *s1, const double *s2, double alo,
                  double ahi, double blo, double bhi, double *a, double *b) {
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0, rr = 0;
  for (long i = 0; i < S; i++) {
    a11 += s1[i] * s1[i];
    b1 += s1[i] * r[i];
    rr += r[i] * r[i];
    if (s2) {
      a12 += s1[i] * s2[i];
      a22 += s2[i] * s2[i];
      b2 += s2[i] * r[i];
    }
  }
  double x = 0, y = 0;
  const double det = a11 * a22 - a12 * a12;
  if (s2 && det > 1e-12 * (a11 * a22 + 1e-300)) {
    x = (b1 * a22 - b2 * a12) / det;
    y = (b2 * a11 - b1 * a12) / det;
  } else if (a11 > 0) {
    x = b1 / a11;
  }
  /* outside the bounds: clamp one, solve the other, keep the better (a 2-D box is small) */
  if (x < alo || x > ahi || (s2 && (y < blo || y > bhi))) {
    double best = INFINITY, bx = 0, by = 0;
    for (int c = 0; c < (s2 ? 4 : 1); c++) {
      double tx, ty;
      if (!s2 || c < 2) { /* a free, b at a bound (or no b) */
        ty = s2 ? (c == 0 ? blo : bhi) : 0;
        tx = a11 > 0 ? (b1 - ty * a12) / a11 : 0;
        tx = clampd(tx, alo, ahi);
      } else { /* b free, a at a bound */
        tx = c == 2 ? alo : ahi;
        ty = a22 > 0 ? clampd((b2 - tx * a12) / a22, blo, bhi) : 0;
      }
      const double ss = rr - 2 * (tx * b1 + ty * b2) + tx * tx * a11 + 2 * tx * ty * a12 +
                        ty * ty * a22;
      if (ss < best) {
        best = ss;
        bx = tx;
        by = ty;
      }
    }
    x = bx;
    y = by;
  }
  *a = x;
  *b = y;
  return rr - 2 * (x * b1 + y * b2) + x * x * a11 + 2 * x * y * a12 + y * y * a22;
}

/* Two text parameters alike (both none, or the same text). */
static int same_text(const char *a, const char *b) {
  return a == b || (a && b && !strcmp(a, b));
}

/* Two probes share a structure when their terms are the same (amplitude and shape parameters,
 * text parameter): cold start's three time-basis probes differ only in their start. */
static int same_structure(const pr_fx_var *a, const pr_fx_var *b) {
  return a->amp == b->amp && a->shape == b->shape && a->amp2 == b->amp2 &&
         a->shape2 == b->shape2 && same_text(a->text_param, b->text_param);
}

/* The grid search of calibrate_fuel on the structure of k's probe q from bv (updated when a
 * better point is found, with *best); rS: the residual in the fit space; sig, sS: scratch. */
static int fuel_grid(pr_diag *D, cand *k, int q, const double *rS, double *bv, double *best,
                     double *sig, double *sS, bd_err *e) {
  const pr_fx_var *var = &k->fx->var[q];
  const int two = var->amp2 >= 0, sh[2] = {var->shape, var->shape2},
            am[2] = {var->amp, var->amp2};
  const int ng = two ? DG_FGRID2 : DG_FGRID;
  const long S = D->S;
  double lo[2] = {0}, hi[2] = {0}, g[2][DG_FGRID];
  for (int t = 0; t <= two; t++) {
    if (sh[t] < 0) continue;
    lo[t] = k->lo[sh[t]];
    hi[t] = k->hi[sh[t]];
  }
  /* the amplitudes' probe value, and their bounds as multiples of it */
  double aref[2], blo[2], bhi[2];
  for (int t = 0; t <= two; t++) {
    aref[t] = var->v[am[t]] > 0 ? var->v[am[t]] : k->fx->param[am[t]].step * 10;
    blo[t] = k->lo[am[t]] / aref[t];
    bhi[t] = k->hi[am[t]] / aref[t];
  }
  for (int t = 0; t <= two; t++)
    if (sh[t] >= 0) grid(lo[t], hi[t], ng, g[t]);
  for (int round = 0; round < DG_FROUNDS; round++) {
    /* one run: every grid point of every term as a probe (its amplitude at aref, the other
     * term's 0) */
    dg_inst in[2 * DG_FGRID];
    int n = 0, np[2] = {0, 0};
    for (int t = 0; t <= two; t++) {
      const int m = sh[t] >= 0 ? ng : 1;
      for (int j = 0; j < m; j++) {
        in[n] = (dg_inst){k->fx, "", {0}, var->text_param, 0};
        memcpy(in[n].v, bv, sizeof in[n].v);
        in[n].v[am[t]] = aref[t];
        if (two) in[n].v[am[1 - t]] = 0;
        if (sh[t] >= 0) in[n].v[sh[t]] = g[t][j];
        n++;
        np[t]++;
      }
    }
    ev v;
    const int rc1 = ev_make(D, &v, in, n, e) || ev_run(D, &v, 1, 0, k->threads, e);
    k->nsims += v.njobs;
    if (rc1) {
      ev_free(&v);
      return -1;
    }
    for (int j = 0; j < n; j++) {
      ev_gather(D, &v, j, sig);
      dg_agg(D, sig, sS + (long)j * S);
    }
    ev_free(&v);
    int bi = -1, bj = -1;
    double ba = 0, bb = 0;
    for (int i = 0; i < np[0]; i++)
      for (int j = 0; j < (two ? np[1] : 1); j++) {
        double a, b;
        const double ss = ls2(S, rS, sS + (long)i * S, two ? sS + (long)(np[0] + j) * S : NULL,
                              blo[0], bhi[0], two ? blo[1] : 0, two ? bhi[1] : 0, &a, &b);
        if (ss < *best) {
          *best = ss;
          bi = i;
          bj = j;
          ba = a;
          bb = b;
        }
      }
    if (bi >= 0) { /* a better point this round */
      bv[am[0]] = ba * aref[0];
      if (sh[0] >= 0) bv[sh[0]] = g[0][bi];
      if (two) {
        bv[am[1]] = bb * aref[1];
        if (sh[1] >= 0) bv[sh[1]] = g[1][bj];
      }
    }
    /* the next grid: between the best's neighbours */
    for (int t = 0; t <= two; t++) {
      if (sh[t] < 0) continue;
      const int c = t == 0 ? (bi >= 0 ? bi : ng / 2) : (bj >= 0 ? bj : ng / 2);
      const double a = g[t][c > 0 ? c - 1 : 0], b = g[t][c < ng - 1 ? c + 1 : ng - 1];
      grid(a, b, ng, g[t]);
    }
  }
  return 0;
}

/* Every structure of the effect's probes is searched (the linear ranking picked k's probe; a
 * cold start decaying with engine work can rank first where one decaying with time fits
 * better once calibrated), from k's start on its own structure and from each other probe's
 * values on theirs; the best structure's probe becomes k's. */
static int calibrate_fuel(pr_diag *D, cand *k, const double *cur, bd_err *e) {
  const long N = D->N, S = D->S;
  double *res = malloc(sizeof(double) * (size_t)N), *rS = malloc(sizeof(double) * (size_t)S);
  double *sig = malloc(sizeof(double) * (size_t)N);
  double *sS = malloc(sizeof(double) * (size_t)S * 2 * DG_FGRID);
  int rc = -1;
  if (!res || !rS || !sig || !sS) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  for (long i = 0; i < N; i++) res[i] = D->meas[i] - cur[i];
  dg_agg(D, res, rS);
  double best = INFINITY, bv[PR_FX_MAXP];
  memcpy(bv, k->v0, sizeof bv);
  if (fuel_grid(D, k, k->var, rS, bv, &best, sig, sS, e)) goto done;
  for (int q = 0; q < k->fx->nvar; q++) {
    const pr_fx_var *vq = &k->fx->var[q];
    int seen = 0;
    for (int p = 0; p < q; p++) seen |= same_structure(vq, &k->fx->var[p]);
    if (same_structure(vq, &k->fx->var[k->var]) || seen) continue;
    double b2 = best, v2[PR_FX_MAXP];
    memcpy(v2, vq->v, sizeof v2);
    if (fuel_grid(D, k, q, rS, v2, &b2, sig, sS, e)) goto done;
    if (b2 < best) {
      best = b2;
      memcpy(bv, v2, sizeof bv);
      k->var = q;
    }
  }
  const pr_fx_var *var = &k->fx->var[k->var];
  /* the model with it: one run with the effect wired (exact, also where the fit is not) */
  memcpy(k->v, bv, sizeof k->v);
  {
    dg_inst in = {k->fx, "", {0}, var->text_param, 0};
    memcpy(in.v, bv, sizeof in.v);
    ev v;
    const int rc1 = ev_make(D, &v, &in, 1, e) || ev_run(D, &v, 1, 0, k->threads, e);
    k->nsims += v.njobs;
    if (rc1) {
      ev_free(&v);
      goto done;
    }
    k->sim = malloc(sizeof(double) * (size_t)N);
    if (!k->sim) {
      ev_free(&v);
      bd_err_set(e, NULL, 0, "out of memory");
      goto done;
    }
    ev_gather(D, &v, 0, k->sim);
    ev_free(&v);
    for (long i = 0; i < N; i++) k->sim[i] += cur[i];
  }
  k->ss = ss_of(D, k->sim, k->tmpS);
  k->at_bound = 0;
  for (int p = 0; p < k->fx->nparam; p++) {
    if (!(var->cal & (1u << p))) continue;
    const double m = 0.01 * (k->hi[p] - k->lo[p]);
    if (k->v[p] <= k->lo[p] + m || k->v[p] >= k->hi[p] - m) k->at_bound |= 1u << p;
  }
  rc = 0;
done:
  free(res);
  free(rS);
  free(sig);
  free(sS);
  return rc;
}

/* ---- significance and consistency --------------------------------------------------------------- */

static void judge(pr_diag *D, cand *k, const double *cur, double ss0) {
  const double rho = rho_of(D, k->sim, k->tmpS), ne = n_eff(D, rho);
  int np = 0;
  for (int p = 0; p < k->fx->nparam; p++) np += (k->fx->var[k->var].cal >> p) & 1u;
  k->share = ss0 > 0 ? (ss0 - k->ss) / ss0 : 0;
  k->dbic = ne * log(k->ss / ss0) + np * log(ne);
  double sm = 0, ss_ = 0, meas = 0;
  for (long i = 0; i < D->N; i++) {
    sm += k->sim[i];
    ss_ += cur[i];
    meas += D->meas[i];
  }
  /* its own change (refitted with the added ones, what they change is theirs) */
  k->d_fuel_pct = meas > 0 ? 100 * (k->nrefit ? k->own_sum : sm - ss_) / meas : 0;
  k->ok = 0;
  if (!(k->ss < ss0)) {
    snprintf(k->why, sizeof k->why, "calibrated, it explains nothing of the residual");
    return;
  }
  if (k->dbic > -DG_BIC) {
    snprintf(k->why, sizeof k->why, "explains %.1f %% of the residual, not significant against "
             "the noise (BIC change %+.1f; needs below -%g)", 100 * k->share, k->dbic, DG_BIC);
    return;
  }
  if (k->share < DG_MIN_SHARE) {
    snprintf(k->why, sizeof k->why, "explains only %.1f %% of the residual (needs %.0f %%)",
             100 * k->share, 100 * DG_MIN_SHARE);
    return;
  }
  {
    /* its amplitude: at least DG_MIN_AMP of the parameter's meaningful step (pr_effect.c),
     * else a negligible mechanism fitted to what the replay leaves */
    const pr_fx_var *var = &k->fx->var[k->var];
    const int a1 = var->amp, a2 = var->amp2;
    const int small = fabs(k->v[a1]) < DG_MIN_AMP * k->fx->param[a1].step &&
                      (a2 < 0 || fabs(k->v[a2]) < DG_MIN_AMP * k->fx->param[a2].step);
    if (small) {
      snprintf(k->why, sizeof k->why, "calibrated to a negligible magnitude (%s %.3g %s)",
               k->fx->param[a1].name, k->v[a1] / k->fx->param[a1].scale, k->fx->param[a1].unit);
      return;
    }
  }
  if (fabs(k->d_fuel_pct) < DG_MIN_FUEL && k->share < DG_BIG_SHARE) {
    snprintf(k->why, sizeof k->why, "explains %.1f %% of the residual but changes the fuel by "
             "only %+.2f %% (needs %.1f %%, or %.0f %% of the residual)", 100 * k->share,
             k->d_fuel_pct, DG_MIN_FUEL, 100 * DG_BIG_SHARE);
    return;
  }
  /* consistency: its amplitude by thirds of the segments (not the phase totals) */
  const long S = D->Sseg;
  double *ac = malloc(sizeof(double) * (size_t)D->S), *ak = malloc(sizeof(double) * (size_t)D->S);
  if (!ac || !ak) {
    free(ac);
    free(ak);
    snprintf(k->why, sizeof k->why, "out of memory");
    return;
  }
  dg_agg(D, cur, ac);
  dg_agg(D, k->sim, ak);
  double etot = 0, rtot = 0;
  for (long i = 0; i < S; i++) {
    const double s = ak[i] - ac[i];
    etot += s * s;
    rtot += (D->mseg[i] - ac[i]) * s;
  }
  const double bbar = etot > 0 ? rtot / etot : 0;
  const double sig2 = k->ss / (double)S * (1 + rho) / (1 - rho);
  double chi2 = 0, worst = 0, beta[DG_SEG];
  int m = 0;
  for (int g = 0; g < DG_SEG; g++) {
    const long i0 = S * g / DG_SEG, i1 = S * (g + 1) / DG_SEG;
    double eg = 0, rg = 0;
    for (long i = i0; i < i1; i++) {
      const double s = ak[i] - ac[i];
      eg += s * s;
      rg += (D->mseg[i] - ac[i]) * s;
    }
    beta[g] = NAN;
    if (eg < DG_SEG_MIN * etot) continue;
    beta[g] = rg / eg;
    chi2 += (beta[g] - bbar) * (beta[g] - bbar) * eg / sig2;
    if (fabs(beta[g] - bbar) > worst) worst = fabs(beta[g] - bbar);
    m++;
  }
  free(ac);
  free(ak);
  /* chi-square quantiles at p = 0.001 for 1 and 2 degrees of freedom */
  const double crit = m == 2 ? 10.83 : 13.82;
  if (m >= 2 && chi2 > crit && worst > DG_SEG_TOL * fabs(bbar)) {
    char b[3][16];
    for (int g = 0; g < DG_SEG; g++)
      snprintf(b[g], sizeof b[g], isnan(beta[g]) ? "-" : "%.2f", beta[g]);
    snprintf(k->why, sizeof k->why, "explains %.1f %% but inconsistently over the test (its "
             "amplitude by thirds %s, %s, %s of the whole's): not this mechanism",
             100 * k->share, b[0], b[1], b[2]);
    return;
  }
  k->ok = 1;
  k->why[0] = '\0';
}

/* ---- the effects already added, refitted with a candidate ------------------------------------ */

/* The effects added so far: each one's change of the model on the calibration vector (as
 * re-simulated when it was added, scaled by later refits), its amplitude parameters and
 * their bounds. */
typedef struct added_set {
  int n;
  double *contrib[PR_DIAG_MAX_ADDED];
  int amp[PR_DIAG_MAX_ADDED], amp2[PR_DIAG_MAX_ADDED];
} added_set;

/* The range of factors f on an amplitude v with bounds lo..hi (both of a pair's amplitudes
 * scale together). */
static void factor_range(double v, double lo, double hi, double *flo, double *fhi) {
  if (v > 0) {
    *flo = fmax(*flo, lo / v);
    *fhi = fmin(*fhi, hi / v);
  } else if (v < 0) {
    *flo = fmax(*flo, hi / v);
    *fhi = fmin(*fhi, lo / v);
  }
}

/* Unknowns of a refit at most: a candidate's factor, the added effects' and a second term. */
#define DG_LS_MAXP (2 + PR_DIAG_MAX_ADDED)

/* Bounded linear least squares: beta (P) minimising |y - X beta| (X: S x P, row-major) with
 * lo <= beta <= hi, by an active set (the worst variable outside its range fixed at its bound,
 * the rest solved again); beta holds the values of fixed variables on entry. 0, or -1 when
 * GSL fails or runs out of memory. */
static int bounded_ls(long S, int P, const double *X, const double *y, const double *lo,
                      const double *hi, double *beta) {
  int fixed[DG_LS_MAXP] = {0};
  assert(P <= DG_LS_MAXP);
  for (int pass = 0; pass <= P; pass++) {
    int nf = 0, map[DG_LS_MAXP];
    for (int q = 0; q < P; q++)
      if (!fixed[q]) map[nf++] = q;
    if (nf > 0) {
      gsl_matrix *M = gsl_matrix_alloc((size_t)S, (size_t)nf);
      gsl_vector *yy = gsl_vector_alloc((size_t)S), *b = gsl_vector_alloc((size_t)nf);
      gsl_matrix *cov = gsl_matrix_alloc((size_t)nf, (size_t)nf);
      gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc((size_t)S, (size_t)nf);
      double chi2;
      int bad = !M || !yy || !b || !cov || !w;
      if (!bad) {
        for (long r = 0; r < S; r++) {
          double v = y[r];
          for (int q = 0; q < P; q++)
            if (fixed[q]) v -= X[r * P + q] * beta[q];
          gsl_vector_set(yy, (size_t)r, v);
          for (int j = 0; j < nf; j++) gsl_matrix_set(M, (size_t)r, (size_t)j, X[r * P + map[j]]);
        }
        bad = gsl_multifit_linear(M, yy, b, cov, &chi2, w) != GSL_SUCCESS;
        for (int j = 0; !bad && j < nf; j++) beta[map[j]] = gsl_vector_get(b, (size_t)j);
      }
      gsl_multifit_linear_free(w);
      gsl_matrix_free(M);
      gsl_matrix_free(cov);
      gsl_vector_free(yy);
      gsl_vector_free(b);
      if (bad) return -1;
    }
    int worst = -1;
    double wd = 0;
    for (int q = 0; q < P; q++) {
      if (fixed[q]) continue;
      const double d = beta[q] < lo[q] ? lo[q] - beta[q] : beta[q] > hi[q] ? beta[q] - hi[q] : 0;
      if (d > wd) wd = d, worst = q;
    }
    if (worst < 0) break;
    beta[worst] = beta[worst] < lo[worst] ? lo[worst] : hi[worst];
    fixed[worst] = 1;
  }
  for (int q = 0; q < P; q++) beta[q] = clampd(beta[q], lo[q], hi[q]);
  return 0;
}

/* The range of each added effect's factor. */
static void added_ranges(const added_set *A, const pr_diag_effect *rec, double *lo, double *hi) {
  for (int i = 0; i < A->n; i++) {
    lo[i] = DG_REFIT_LO, hi[i] = DG_REFIT_HI;
    factor_range(rec[i].v[A->amp[i]], rec[i].lo[A->amp[i]], rec[i].hi[A->amp[i]], &lo[i], &hi[i]);
    if (A->amp2[i] >= 0)
      factor_range(rec[i].v[A->amp2[i]], rec[i].lo[A->amp2[i]], rec[i].hi[A->amp2[i]], &lo[i],
                   &hi[i]);
  }
}

/* The model cur plus beta times each change, fitted in the fit space within lo..hi (beta holds
 * the start: 1 on a candidate's change, 0 on the added effects'): the changes are kch (a
 * candidate's, N; or NULL) then the added effects'. The fitted model into t (N). */
static int refit_fit(const pr_diag *D, const double *cur, const double *kch, const added_set *A,
                     const double *lo, const double *hi, double *beta, double *t) {
  const long S = D->S, N = D->N;
  const int k0 = kch != NULL, P = k0 + A->n;
  double *X = malloc(sizeof(double) * (size_t)(S * P)), *y = malloc(sizeof(double) * (size_t)S);
  double *a = malloc(sizeof(double) * (size_t)S);
  int rc = -1;
  if (!X || !y || !a) goto done;
  for (int c = 0; c < P; c++) {
    dg_agg(D, c < k0 ? kch : A->contrib[c - k0], a);
    for (long r = 0; r < S; r++) X[r * P + c] = a[r];
  }
  dg_agg(D, cur, a); /* y: the residual of the model before (the start gives it) */
  for (long r = 0; r < S; r++) y[r] = D->mseg[r] - a[r];
  if (bounded_ls(S, P, X, y, lo, hi, beta)) goto done;
  for (long i = 0; i < N; i++) {
    t[i] = cur[i] + (k0 ? beta[0] * kch[i] : 0);
    for (int c = 0; c < A->n; c++) t[i] += beta[k0 + c] * A->contrib[c][i];
  }
  rc = 0;
done:
  free(X);
  free(y);
  free(a);
  return rc;
}

/* ---- other shapes of an added fuel effect, refitted with a candidate --------------------------- */

/* A fuel effect found first can take a shape that absorbs some of an effect found later (a
 * cold start decaying with engine work over the whole test takes part of a constant accessory
 * load's share), and an amplitude refit cannot undo a shape. So the first added fuel effect's
 * shapes are columns of the refits too: each term of each of its probes' structures (cold
 * start: decay with time, decay with engine work, time plus catalyst heating) on a grid of its
 * shape parameter over the bounds, watched on the current model (one evaluation per round)
 * and corrected to the fuel without the effect. A candidate is refitted with the added effect
 * at every structure and grid point (bounded linear least squares, as the amplitude refits);
 * the best replaces the amplitude refit when it fits better, and the added effects reshaped
 * alone are what candidates are judged against (refit_only). */
#define DG_SHAPE_COLS PR_MAX_WATCH
#define DG_RESHAPE_K 10.0
#define DG_SHAPE_GRID 10

typedef struct shape_term {
  const char *text_param;      /* the probes' text parameter (NULL: none) */
  int amp, shape;              /* its amplitude and shape parameters */
  int c0, n;                   /* its columns */
} shape_term;

typedef struct shapes {
  int i;                       /* the added effect (index in D->added), -1: none */
  int nterm;
  shape_term term[2 * PR_FX_MAXVAR];
  int nst;                     /* structures: one or two terms, as a probe variant has */
  struct {
    int var, nt, t[2];         /* the variant, its terms */
  } st[PR_FX_MAXVAR];
  int ncol;
  double *col[DG_SHAPE_COLS];  /* each column: the fuel change at amplitude aref (N) */
  double *colS;                /* the same in the fit space (ncol x S) */
  double val[DG_SHAPE_COLS];   /* its shape parameter's value, SI */
  double aref[DG_SHAPE_COLS];  /* the amplitude it was watched at */
  double alo[DG_SHAPE_COLS], ahi[DG_SHAPE_COLS]; /* the amplitude's bounds over aref */
} shapes;

static void shapes_free(shapes *SH) {
  for (int c = 0; c < SH->ncol; c++) free(SH->col[c]);
  free(SH->colS);
  memset(SH, 0, sizeof *SH);
  SH->i = -1;
}

/* The term (text, amp, shape) of SH, added when new; -1 when SH is full. */
static int shape_term_of(shapes *SH, const char *text, int amp, int shape) {
  for (int w = 0; w < SH->nterm; w++)
    if (SH->term[w].amp == amp && SH->term[w].shape == shape &&
        same_text(SH->term[w].text_param, text))
      return w;
  if (SH->nterm >= 2 * PR_FX_MAXVAR) return -1;
  SH->term[SH->nterm] = (shape_term){text, amp, shape, 0, 0};
  return SH->nterm++;
}

/* The shapes of the first added fuel effect on the current model (nothing when none is
 * added or it has no shape parameter). */
static int shapes_make(pr_diag *D, const added_set *A, shapes *SH, bd_err *e) {
  memset(SH, 0, sizeof *SH);
  SH->i = -1;
  int ia = -1;
  for (int j = 0; j < A->n && j < D->nadded && ia < 0; j++)
    if (D->added[j].fx->kind == PR_FX_FUEL) ia = j;
  if (ia < 0) return 0;
  const dg_inst *ai = &D->added[ia];
  const pr_effect *fx = ai->fx;
  for (int q = 0; q < fx->nvar; q++) {
    const pr_fx_var *var = &fx->var[q];
    if (var->shape < 0 || (var->amp2 >= 0 && var->shape2 < 0)) continue;
    const int nt = var->amp2 >= 0 ? 2 : 1;
    int t[2] = {-1, -1};
    for (int u = 0; u < nt; u++)
      t[u] = shape_term_of(SH, var->text_param, u ? var->amp2 : var->amp,
                           u ? var->shape2 : var->shape);
    if (t[0] < 0 || (nt > 1 && t[1] < 0)) continue;
    int dup = 0;
    for (int s = 0; s < SH->nst; s++)
      dup |= SH->st[s].nt == nt && SH->st[s].t[0] == t[0] && SH->st[s].t[1] == t[1];
    if (!dup) {
      SH->st[SH->nst].var = q;
      SH->st[SH->nst].nt = nt;
      SH->st[SH->nst].t[0] = t[0];
      SH->st[SH->nst].t[1] = t[1];
      SH->nst++;
    }
  }
  if (SH->nst == 0) return 0;
  double lo[PR_FX_MAXP], hi[PR_FX_MAXP];
  if (bounds(D, fx, lo, hi, e)) return -1;
  const int per = SH->nterm * DG_SHAPE_GRID <= DG_SHAPE_COLS ? DG_SHAPE_GRID
                                                              : DG_SHAPE_COLS / SH->nterm;
  dg_inst in[DG_SHAPE_COLS];
  int n = 0;
  for (int w = 0; w < SH->nterm; w++) {
    shape_term *tm = &SH->term[w];
    double g[DG_SHAPE_GRID];
    grid(lo[tm->shape], hi[tm->shape], per, g);
    tm->c0 = n;
    tm->n = per;
    for (int q = 0; q < per; q++, n++) {
      in[n] = (dg_inst){fx, "", {0}, tm->text_param, 0};
      memcpy(in[n].v, ai->v, sizeof in[n].v);
      for (int x = 0; x < fx->nvar; x++) { /* every term off but this one */
        in[n].v[fx->var[x].amp] = 0;
        if (fx->var[x].amp2 >= 0) in[n].v[fx->var[x].amp2] = 0;
      }
      SH->aref[n] = fx->param[tm->amp].step * 10;
      in[n].v[tm->amp] = SH->aref[n];
      in[n].v[tm->shape] = SH->val[n] = g[q];
      SH->alo[n] = lo[tm->amp] / SH->aref[n];
      SH->ahi[n] = hi[tm->amp] / SH->aref[n];
    }
  }
  const long N = D->N, S = D->S;
  ev v;
  if (ev_make(D, &v, in, n, e) || ev_run(D, &v, 1, 0, 0, e)) {
    ev_free(&v);
    return -1;
  }
  double *simv = malloc(sizeof(double) * (size_t)N);
  SH->colS = malloc(sizeof(double) * (size_t)(S * n));
  int rc = simv && SH->colS ? 0 : -1;
  if (!rc) ev_gather(D, &v, -1, simv);
  for (int c = 0; !rc && c < n; c++) {
    if (!(SH->col[c] = malloc(sizeof(double) * (size_t)N))) {
      rc = -1;
      break;
    }
    SH->ncol = c + 1;
    ev_gather(D, &v, c, SH->col[c]);
    /* watched, the probe scales the fuel with the effect; without it is what it would scale */
    for (long s = 0; s < N; s++)
      SH->col[c][s] *= simv[s] > 1e-9 ? clampd((simv[s] - A->contrib[ia][s]) / simv[s], 0, 2) : 0;
    dg_agg(D, SH->col[c], SH->colS + (long)c * S);
  }
  ev_free(&v);
  free(simv);
  if (rc) {
    shapes_free(SH);
    return bd_err_set(e, NULL, 0, "out of memory");
  }
  SH->i = ia;
  return 0;
}

/* A refit with the added effect SH->i at another shape. */
typedef struct reshape {
  double ss;                   /* fit-space sum of squares */
  int st, c[2];                /* the structure and its terms' columns */
  double a[2];                 /* their amplitudes over aref */
  double beta[DG_LS_MAXP];     /* the factor on kch (if any), then each added effect's factor
                                  less one (SH->i's unused) */
} reshape;

/* The best refit of the model cur with the change kch (N, or NULL; factor within lo[0]..hi[0])
 * and the added effects (factor - 1 within their lo..hi, after kch's) with SH->i at each of
 * its shapes; best->ss INFINITY when none. */
static int reshape_fit(const pr_diag *D, const shapes *SH, const double *cur, const double *kch,
                       const added_set *A, const double *lo, const double *hi, reshape *best) {
  const long S = D->S;
  const int k0 = kch != NULL, ia = SH->i;
  best->ss = INFINITY;
  if (ia < 0) return 0;
  /* base columns: kch, the other added effects; then up to two terms */
  int idx[DG_LS_MAXP], nb = 0;
  if (k0) idx[nb++] = 0;
  for (int j = 0; j < A->n; j++)
    if (j != ia) idx[nb++] = k0 + j;
  const int Pmax = nb + 2;
  double *X = malloc(sizeof(double) * (size_t)(S * Pmax)), *y = malloc(sizeof(double) * (size_t)S);
  double *a = malloc(sizeof(double) * (size_t)S), *B = malloc(sizeof(double) * (size_t)(S * nb + 1));
  int rc = -1;
  if (!X || !y || !a || !B) goto done;
  for (int c = 0; c < nb; c++) {
    dg_agg(D, idx[c] < k0 ? kch : A->contrib[idx[c] - k0], a);
    for (long r = 0; r < S; r++) B[r * nb + c] = a[r];
  }
  dg_agg(D, cur, y);
  dg_agg(D, A->contrib[ia], a);
  for (long r = 0; r < S; r++) y[r] = D->mseg[r] - y[r] + a[r]; /* without the added effect */
  for (int s = 0; s < SH->nst; s++) {
    const int nt = SH->st[s].nt;
    const shape_term *t0 = &SH->term[SH->st[s].t[0]], *t1 = nt > 1 ? &SH->term[SH->st[s].t[1]] : NULL;
    const int P = nb + nt;
    for (int q0 = 0; q0 < t0->n; q0++)
      for (int q1 = 0; q1 < (t1 ? t1->n : 1); q1++) {
        const int c[2] = {t0->c0 + q0, t1 ? t1->c0 + q1 : -1};
        double blo[DG_LS_MAXP], bhi[DG_LS_MAXP], beta[DG_LS_MAXP];
        for (int j = 0; j < nb; j++) {
          blo[j] = lo[idx[j]];
          bhi[j] = hi[idx[j]];
          beta[j] = idx[j] < k0 ? 1 : 0;
        }
        for (int u = 0; u < nt; u++) {
          blo[nb + u] = SH->alo[c[u]];
          bhi[nb + u] = SH->ahi[c[u]];
          beta[nb + u] = 0;
        }
        for (long r = 0; r < S; r++) {
          for (int j = 0; j < nb; j++) X[r * P + j] = B[r * nb + j];
          for (int u = 0; u < nt; u++) X[r * P + nb + u] = SH->colS[(long)c[u] * S + r];
        }
        if (bounded_ls(S, P, X, y, blo, bhi, beta)) goto done;
        double ss = 0;
        for (long r = 0; r < S; r++) {
          double f = y[r];
          for (int j = 0; j < P; j++) f -= X[r * P + j] * beta[j];
          ss += f * f;
        }
        if (ss < best->ss) {
          best->ss = ss;
          best->st = s;
          best->c[0] = c[0];
          best->c[1] = c[1];
          best->a[0] = beta[nb];
          best->a[1] = nt > 1 ? beta[nb + 1] : 0;
          for (int j = 0; j < DG_LS_MAXP; j++) best->beta[j] = 0;
          for (int j = 0; j < nb; j++) best->beta[idx[j]] = beta[j];
        }
      }
  }
  rc = 0;
done:
  free(X);
  free(y);
  free(a);
  free(B);
  return rc;
}

/* The added effect SH->i's parameters and change (N, into ch) under refit rs. */
static void reshape_apply(const pr_diag *D, const shapes *SH, const reshape *rs, double *v,
                          double *ch) {
  const dg_inst *ai = &D->added[SH->i];
  const pr_effect *fx = ai->fx;
  memcpy(v, ai->v, sizeof(double) * PR_FX_MAXP);
  for (int x = 0; x < fx->nvar; x++) {
    v[fx->var[x].amp] = 0;
    if (fx->var[x].amp2 >= 0) v[fx->var[x].amp2] = 0;
  }
  for (long i = 0; ch && i < D->N; i++) ch[i] = 0;
  for (int u = 0; u < SH->st[rs->st].nt; u++) {
    const int c = rs->c[u];
    const shape_term *tm = &SH->term[SH->st[rs->st].t[u]];
    v[tm->amp] = rs->a[u] * SH->aref[c];
    v[tm->shape] = SH->val[c];
    for (long i = 0; ch && i < D->N; i++) ch[i] += rs->a[u] * SH->col[c][i];
  }
}

/* The fit-space sum of squares of the model with only the added effects refitted (no
 * candidate): what a candidate refitted with them is judged against, since the refits alone
 * would give that much (*ss = ss0 when there is nothing to refit). */
static int refit_only(const pr_diag *D, const double *cur, const added_set *A,
                      const pr_diag_effect *rec, const shapes *SH, double ss0, double *ss) {
  *ss = ss0;
  if (A->n <= 0) return 0;
  double lo[PR_DIAG_MAX_ADDED], hi[PR_DIAG_MAX_ADDED], beta[PR_DIAG_MAX_ADDED];
  added_ranges(A, rec, lo, hi);
  for (int q = 0; q < A->n; q++) {
    if (!(lo[q] <= 1 && 1 <= hi[q])) lo[q] = hi[q] = 1; /* at a bound already: as it is */
    lo[q] -= 1, hi[q] -= 1, beta[q] = 0;
  }
  double *t = malloc(sizeof(double) * (size_t)D->N), *tmp = malloc(sizeof(double) * (size_t)D->S);
  int rc = !t || !tmp || refit_fit(D, cur, NULL, A, lo, hi, beta, t) ? -1 : 0;
  if (!rc) *ss = fmin(ss0, ss_of(D, t, tmp));
  reshape rs;
  if (!rc && (rc = reshape_fit(D, SH, cur, NULL, A, lo, hi, &rs)) == 0) *ss = fmin(*ss, rs.ss);
  free(t);
  free(tmp);
  return rc;
}

/* Candidate k's change (a factor on it) and the added effects' changes (a factor each) fitted
 * together to the residual in the fit space, within bounds. Keeps the result in k when it fits
 * better than k alone and moves an added effect by more than DG_REFIT_MIN. */
static int joint_refit(const pr_diag *D, cand *k, const double *cur, const added_set *A,
                       const pr_diag_effect *rec, const shapes *SH) {
  k->nrefit = 0;
  k->rs = 0;
  if (A->n <= 0 || !k->sim) return 0;
  const pr_fx_var *var = &k->fx->var[k->var];
  const long N = D->N;
  const int P = 1 + A->n;
  double lo[1 + PR_DIAG_MAX_ADDED], hi[1 + PR_DIAG_MAX_ADDED], beta[1 + PR_DIAG_MAX_ADDED];
  lo[0] = DG_REFIT_LO, hi[0] = 1 / DG_REFIT_LO;
  factor_range(k->v[var->amp], k->lo[var->amp], k->hi[var->amp], &lo[0], &hi[0]);
  if (var->amp2 >= 0) factor_range(k->v[var->amp2], k->lo[var->amp2], k->hi[var->amp2], &lo[0], &hi[0]);
  added_ranges(A, rec, lo + 1, hi + 1);
  int inside = 1; /* every factor may stay 1: else the amplitudes stay as they are */
  for (int q = 0; q < P; q++) inside &= lo[q] <= 1 && 1 <= hi[q];
  /* unknowns: the factor on k's change, and each added effect's factor minus one (for the
   * reshapes, one at a bound stays as it is) */
  for (int q = 0; q < P; q++) {
    if (!(lo[q] <= 1 && 1 <= hi[q])) lo[q] = hi[q] = 1;
    if (q > 0) lo[q] -= 1, hi[q] -= 1;
    beta[q] = q == 0 ? 1 : 0;
  }
  double *kch = malloc(sizeof(double) * (size_t)N), *t = malloc(sizeof(double) * (size_t)N);
  int rc = -1;
  if (!kch || !t) goto done;
  for (long i = 0; i < N; i++) kch[i] = k->sim[i] - cur[i];
  const double k_ss = k->ss; /* as calibrated */
  if (inside) {
    if (refit_fit(D, cur, kch, A, lo, hi, beta, t)) goto done;
    double moved = 0;
    for (int c = 0; c < A->n; c++) moved = fmax(moved, fabs(beta[1 + c]));
    const double ss = moved > DG_REFIT_MIN ? ss_of(D, t, k->tmpS) : INFINITY;
    if (ss < k->ss) {
      double own = 0;
      for (long i = 0; i < N; i++) own += beta[0] * kch[i];
      k->own_sum = own;
      memcpy(k->sim, t, sizeof(double) * (size_t)N);
      k->ss = ss;
      k->nrefit = A->n;
      for (int c = 0; c < A->n; c++) k->refit[c] = 1 + beta[1 + c];
      k->v[var->amp] *= beta[0];
      if (var->amp2 >= 0) k->v[var->amp2] *= beta[0];
    }
  }
  /* the first added fuel effect at another shape; the candidate's factor within its bounds and
   * DG_RESHAPE_K (its calibration saw the added effect's shape take part of its share) */
  lo[0] = 1 / DG_RESHAPE_K, hi[0] = DG_RESHAPE_K;
  factor_range(k->v[var->amp], k->lo[var->amp], k->hi[var->amp], &lo[0], &hi[0]);
  if (var->amp2 >= 0) factor_range(k->v[var->amp2], k->lo[var->amp2], k->hi[var->amp2], &lo[0], &hi[0]);
  if (!(lo[0] <= 1 && 1 <= hi[0])) lo[0] = hi[0] = 1;
  reshape rs;
  if (reshape_fit(D, SH, cur, kch, A, lo, hi, &rs)) goto done;
  rc = 0;
  if (!(rs.ss < k->ss) || !(rs.ss < k_ss)) goto done;
  if (!k->rs_ch && !(k->rs_ch = malloc(sizeof(double) * (size_t)N))) {
    rc = -1;
    goto done;
  }
  reshape_apply(D, SH, &rs, k->rs_v, k->rs_ch);
  /* its amplitude: as calibrated times the reshape's factor (replacing an amplitude refit) */
  const double f0 = rs.beta[0] / (k->nrefit ? beta[0] : 1);
  k->v[var->amp] *= f0;
  if (var->amp2 >= 0) k->v[var->amp2] *= f0;
  double own = 0;
  for (long i = 0; i < N; i++) {
    own += rs.beta[0] * kch[i];
    t[i] = cur[i] + rs.beta[0] * kch[i] - A->contrib[SH->i][i] + k->rs_ch[i];
    for (int c = 0; c < A->n; c++)
      if (c != SH->i) t[i] += rs.beta[1 + c] * A->contrib[c][i];
  }
  k->own_sum = own;
  memcpy(k->sim, t, sizeof(double) * (size_t)N);
  k->ss = ss_of(D, t, k->tmpS);
  k->nrefit = A->n;
  for (int c = 0; c < A->n; c++) k->refit[c] = c == SH->i ? 1 : 1 + rs.beta[1 + c];
  k->rs = 1;
  k->rs_var = SH->st[rs.st].var;
done:
  free(kch);
  free(t);
  return rc;
}

/* Effect instance i of the added ones with its amplitudes times f. */
static void scale_inst(dg_inst *in, const added_set *A, int i, double f) {
  in->v[A->amp[i]] *= f;
  if (A->amp2[i] >= 0) in->v[A->amp2[i]] *= f;
}

/* ---- calibrating the round's candidates side by side ----------------------------------------- */

/* Each candidate's calibration is independent of the others' (all add to the same model
 * before), so up to D->jobs of them run at once on threads of their own, each running its
 * simulations one at a time when there are enough of them to share the CPUs, else on the
 * CPUs left to it; every result is the same as one after the other (nothing is shared but the
 * read-only tests and the simulation count). */
typedef struct calpool {
  pr_diag *D;
  cand *cands;
  const int *sel;
  const double *cur, *plain0;
  double ss0;
  double ss_ro;                 /* the added effects refitted alone (refit_only) */
  const added_set *A;           /* the effects added so far, refitted with each candidate */
  const pr_diag_effect *rec;    /* their records (parameters, bounds) */
  const shapes *SH;             /* the first added fuel effect's other shapes */
} calpool;

/* Calibrate and judge the round's candidate i (dg_par_for). */
static void cal_one(void *arg, int i) {
  calpool *p = arg;
  cand *k = &p->cands[p->sel[i]];
  k->tmpS = malloc(sizeof(double) * (size_t)p->D->S);
  if (!k->tmpS) k->rc = bd_err_set(&k->err, NULL, 0, "out of memory");
  else if (!(k->rc = calibrate(p->D, k, p->cur, p->plain0, &k->err))) {
    if (joint_refit(p->D, k, p->cur, p->A, p->rec, p->SH))
      k->rc = bd_err_set(&k->err, NULL, 0, "out of memory");
    else
      judge(p->D, k, p->cur, k->nrefit ? p->ss_ro : p->ss0);
  }
  free(k->tmpS);
  k->tmpS = NULL;
}

static int calibrate_all(pr_diag *D, cand *cands, const int *sel, int n, const double *cur,
                         const double *plain0, double ss0, const added_set *A,
                         const pr_diag_effect *rec, const shapes *SH, bd_err *e) {
  if (n <= 0) return 0;
  calpool p = {D, cands, sel, cur, plain0, ss0, ss0, A, rec, SH};
  if (refit_only(D, cur, A, rec, SH, ss0, &p.ss_ro))
    return bd_err_set(e, NULL, 0, "out of memory");
  if (D->o.verbose && A->n > 0 && p.ss_ro < ss0)
    fprintf(stderr, "diagnose: the added effects refitted alone explain %.1f %% of the residual; "
            "a candidate refitted with them is judged against that\n", 100 * (ss0 - p.ss_ro) / ss0);
  const int nt = D->jobs < n ? D->jobs : n;
  for (int i = 0; i < n; i++) {
    cand *k = &cands[sel[i]];
    k->threads = D->jobs / nt > 1 ? D->jobs / nt : 1;
    k->nsims = 0;
    k->rc = 0;
    k->err = (bd_err){0};
  }
  gsl_error_handler_t *old = gsl_set_error_handler_off(); /* once, for every thread */
  dg_par_for(n, nt, cal_one, &p);
  gsl_set_error_handler(old);
  for (int i = 0; i < n; i++)
    if (cands[sel[i]].rc) {
      *e = cands[sel[i]].err;
      if (!e->set) bd_err_set(e, D->o.vehicle, 0, "calibration failed");
      return -1;
    }
  return 0;
}

/* ---- the loop -------------------------------------------------------------------------------------- */

/* The calibrated parameters of an effect that are within 1 % of the range from a bound. */
static unsigned at_bounds(const pr_diag_effect *x) {
  unsigned m = 0;
  for (int p = 0; p < x->fx->nparam; p++) {
    if (!(x->cal & (1u << p))) continue;
    const double d = 0.01 * (x->hi[p] - x->lo[p]);
    if (x->v[p] <= x->lo[p] + d || x->v[p] >= x->hi[p] - d) m |= 1u << p;
  }
  return m;
}

/* A round's results of candidate k freed. */
static void cand_clear(cand *k) {
  free(k->sim);
  free(k->rs_ch);
  k->sim = k->rs_ch = NULL;
}

/* Added effect i as refitted with candidate k (its amplitudes scaled, or another shape). */
static void refitted_inst(const cand *k, const added_set *A, const shapes *SH, int i,
                          dg_inst *in) {
  if (k->rs && i == SH->i) {
    memcpy(in->v, k->rs_v, sizeof in->v);
    in->text_param = in->fx->var[k->rs_var].text_param;
  } else if (i < k->nrefit) {
    scale_inst(in, A, i, k->refit[i]);
  }
}

static int considered(const pr_diag *D, const pr_effect *fx) {
  for (int i = 0; i < D->nadded; i++)
    if (D->added[i].fx == fx) return 0;
  const char *only = D->o.only;
  if (!only) return 1;
  const size_t l = strlen(fx->name);
  for (const char *p = only; (p = strstr(p, fx->name)) != NULL; p += l)
    if ((p == only || p[-1] == ',') && (p[l] == '\0' || p[l] == ',')) return 1;
  return 0;
}

/* Record effect k (added or rejected) in the result. */
static void record(const cand *k, pr_diag_effect *out) {
  memset(out, 0, sizeof *out);
  out->fx = k->fx;
  snprintf(out->variant, sizeof out->variant, "%s", k->fx->var[k->var].label);
  memcpy(out->v, k->v, sizeof out->v);
  memcpy(out->lo, k->lo, sizeof out->lo);
  memcpy(out->hi, k->hi, sizeof out->hi);
  out->cal = k->fx->var[k->var].cal;
  out->at_bound = k->at_bound;
  out->dbic = k->dbic;
  out->d_fuel_pct = k->d_fuel_pct;
  snprintf(out->why, sizeof out->why, "%s", k->why);
}

int dg_loop(pr_diag *D, pr_diag_result *r, bd_err *e) {
  const long N = D->N;
  double *cur = malloc(sizeof(double) * (size_t)N);
  double *res = malloc(sizeof(double) * (size_t)N);
  double *sig = malloc(sizeof(double) * (size_t)N);
  double *plain0 = malloc(sizeof(double) * (size_t)N);
  double *sigS = malloc(sizeof(double) * (size_t)D->S), *resS = malloc(sizeof(double) * (size_t)D->S);
  cand *cands = calloc((size_t)pr_neffects, sizeof *cands);
  int rc = -1;
  if (!cur || !res || !sig || !plain0 || !sigS || !resS || !cands) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  /* the model before: the files' before arrays */
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    for (long a = 0; a < f->na; a++) cur[f->off + a] = f->before[f->ai[a]];
  }
  const double ss_before = ss1_of(D, cur); /* the reported shares' reference */
  double fuel_prev = 0;                     /* the model's fuel, for each effect's change */
  for (long i = 0; i < N; i++) fuel_prev += cur[i];
  /* until something is added, the model after is the model before */
  dg_after_is_before(D, 0);
  {
    double d = 0;
    for (long i = 1; i < N; i++) d += (D->meas[i] - cur[i] - D->meas[i - 1] + cur[i - 1]) *
                                      (D->meas[i] - cur[i] - D->meas[i - 1] + cur[i - 1]);
    r->noise_gps = N > 1 ? sqrt(d / (2.0 * (double)(N - 1))) : 0;
  }
  added_set A = {0};           /* the effects added, for the refits */
  shapes SH = {.i = -1};       /* the first added fuel effect's other shapes, each round */
  int banned[64] = {0};        /* effects that fitted worse once re-simulated */
  char kept_why[64][160];      /* and why */
  assert(pr_neffects <= 64);
  const int maxfx = D->o.max_effects < 0   ? 0
                    : D->o.max_effects > 0 ? D->o.max_effects
                                           : PR_DIAG_MAX_ADDED;
  int last_round_valid = 0;
  while (D->nadded < maxfx) {
    const double ss0 = ss_of(D, cur, D->tmpS), ss0_1 = ss1_of(D, cur);
    for (long i = 0; i < N; i++) res[i] = D->meas[i] - cur[i];
    dg_agg(D, res, resS);
    /* probes: fuel effects unwired in one evaluation with the model, load effects one each */
    dg_inst fuel[PR_MAX_WATCH];
    int fmap[PR_MAX_WATCH][2], nfuel = 0;
    ev lev[64];
    int lmap[64][2], nload = 0;
    memset(lev, 0, sizeof lev);
    ev pev; /* the model on the measured speed itself: the load probes' reference */
    memset(&pev, 0, sizeof pev);
    ev fev;
    memset(&fev, 0, sizeof fev);
    int err = 0;
    for (int x = 0; x < pr_neffects && !err; x++) {
      const pr_effect *fx = &pr_effects[x];
      cands[x] = (cand){0};
      cands[x].fx = fx;
      cands[x].var = -1;
      if (!considered(D, fx) || banned[x]) continue;
      if (bounds(D, fx, cands[x].lo, cands[x].hi, e)) {
        err = 1;
        break;
      }
      for (int q = 0; q < fx->nvar; q++) {
        dg_inst in = {fx, "", {0}, fx->var[q].text_param, fx->kind == PR_FX_LOAD};
        memcpy(in.v, fx->var[q].v, sizeof in.v);
        if (fx->kind == PR_FX_FUEL) {
          assert(nfuel < PR_MAX_WATCH);
          fmap[nfuel][0] = x;
          fmap[nfuel][1] = q;
          fuel[nfuel++] = in;
        } else {
          assert(nload < 64);
          lmap[nload][0] = x;
          lmap[nload][1] = q;
          if (ev_make(D, &lev[nload], &in, 1, e)) err = 1;
          lev[nload++].plain = 1;
        }
      }
    }
    if (!err && ev_make(D, &fev, fuel, nfuel, e)) err = 1;
    if (!err && nload && ev_make(D, &pev, NULL, 0, e)) err = 1;
    pev.plain = 1;
    if (!err) {
      ev all[66];
      int na = 0;
      all[na++] = fev;
      if (nload) all[na++] = pev;
      for (int i = 0; i < nload; i++) all[na++] = lev[i];
      err = ev_run(D, all, na, 0, 0, e) != 0;
      na = 0;
      fev = all[na++];
      if (nload) pev = all[na++];
      for (int i = 0; i < nload; i++) lev[i] = all[na++];
    }
    if (!err && nload) ev_gather(D, &pev, -1, plain0);
    /* linear fits of every probe */
    for (int i = 0; !err && i < nfuel + nload; i++) {
      const int x = i < nfuel ? fmap[i][0] : lmap[i - nfuel][0];
      const int q = i < nfuel ? fmap[i][1] : lmap[i - nfuel][1];
      cand *k = &cands[x];
      if (i < nfuel) {
        ev_gather(D, &fev, i, sig);
      } else {
        ev_gather(D, &lev[i - nfuel], -1, sig);
        for (long s = 0; s < N; s++) sig[s] -= plain0[s];
      }
      dg_agg(D, sig, sigS);
      double ss = 0, sr = 0;
      for (long s = 0; s < D->S; s++) {
        ss += sigS[s] * sigS[s];
        sr += sigS[s] * resS[s];
      }
      if (!(ss > 0)) continue;
      const pr_fx_var *var = &k->fx->var[q];
      const int amp = var->amp;
      const double a0 = var->v[amp];
      double blo = k->lo[amp] / a0, bhi = k->hi[amp] / a0;
      if (a0 < 0) {
        const double t = blo;
        blo = bhi;
        bhi = t;
      }
      const double beta = clampd(sr / ss, blo, bhi);
      const double dss = 2 * beta * sr - beta * beta * ss;
      if (dss > k->lin_dss) {
        k->lin_dss = dss;
        k->var = q;
        memcpy(k->v0, var->v, sizeof k->v0);
        k->v0[amp] = beta * a0;
      }
    }
    ev_free(&fev);
    ev_free(&pev);
    for (int i = 0; i < nload; i++) ev_free(&lev[i]);
    if (err) goto done;
    /* rank, calibrate the best few, judge */
    int order[64], no = 0;
    for (int x = 0; x < pr_neffects; x++)
      if (cands[x].var >= 0 && cands[x].lin_dss > 0) order[no++] = x;
    for (int a = 1; a < no; a++)
      for (int b = a; b > 0 && cands[order[b]].lin_dss > cands[order[b - 1]].lin_dss; b--) {
        const int t = order[b];
        order[b] = order[b - 1];
        order[b - 1] = t;
      }
    int best = -1, ncal = 0, sel[DG_TOP];
    const double rho0 = rho_of(D, cur, D->tmpS), ne0 = n_eff(D, rho0);
    for (int a = 0; a < no; a++) {
      cand *k = &cands[order[a]];
      memcpy(k->v, k->v0, sizeof k->v);
      /* calibrate the best few: those whose linear fit is within DG_TOP_FRAC of the best's
       * and could, calibrated to DG_CAL_GAIN times their linear fit, pass the criterion */
      int np = 0;
      for (int p = 0; p < k->fx->nparam; p++) np += (k->fx->var[k->var].cal >> p) & 1u;
      const double opt = fmin(DG_CAL_GAIN * k->lin_dss, 0.99 * ss0);
      const double bic_opt = ne0 * log((ss0 - opt) / ss0) + np * log(ne0);
      if (ncal >= DG_TOP || k->lin_dss < DG_TOP_FRAC * cands[order[0]].lin_dss ||
          bic_opt > -DG_BIC) {
        snprintf(k->why, sizeof k->why, "its probe's linear fit explains %.1f %% of the "
                 "residual (ranked %d)%s; not calibrated", 100 * k->lin_dss / ss0, a + 1,
                 bic_opt > -DG_BIC ? ", too little to become significant" : "");
        continue;
      }
      sel[ncal++] = order[a];
    }
    shapes_free(&SH);
    if (ncal > 0 && shapes_make(D, &A, &SH, e)) goto done;
    if (calibrate_all(D, cands, sel, ncal, cur, plain0, ss0, &A, r->added, &SH, e)) goto done;
    for (int a = 0; a < ncal; a++) {
      const cand *k = &cands[sel[a]];
      if (D->o.verbose)
        fprintf(stderr, "diagnose: calibrating %s (%s; linear fit explains %.1f %%)\n"
                "diagnose:   %s: %.1f %% of the residual, BIC %+.1f (%ld simulations)%s%s\n",
                k->fx->name, k->fx->var[k->var].label, 100 * k->lin_dss / ss0, k->fx->name,
                100 * k->share, k->dbic, k->nsims, k->ok ? ", accepted" : ": ", k->why);
      if (k->ok && (best < 0 || k->dbic < cands[best].dbic)) best = sel[a];
    }
    for (int x = 0; x < pr_neffects; x++)
      if (considered(D, &pr_effects[x]) && !banned[x] &&
          (cands[x].var < 0 || cands[x].lin_dss <= 0)) {
        if (cands[x].var < 0) cands[x].var = 0;
        memcpy(cands[x].v, pr_effects[x].var[cands[x].var].v, sizeof cands[x].v);
        snprintf(cands[x].why, sizeof cands[x].why,
                 "its signature does not fit the residual at any allowed magnitude");
      }
    last_round_valid = 1;
    /* A close call between accepted candidates is decided on the model re-simulated with each,
     * its driver traces learnt afresh: the calibration's quick model (fuel effects on the learnt
     * trace, load effects by their change on the measured speed) finds parameters, but two
     * effects acting in the same places fit it almost alike, while the true one re-simulated
     * reproduces the test. */
    {
      int acc[DG_TOP], nacc = 0;
      for (int a = 0; a < no && nacc < DG_TOP; a++)
        if (cands[order[a]].ok) acc[nacc++] = order[a];
      if (nacc > DG_CLOSE_N) nacc = DG_CLOSE_N;
      for (int a = 1; a < nacc; a++)
        for (int b = a; b > 0 && cands[acc[b]].dbic < cands[acc[b - 1]].dbic; b--) {
          const int t = acc[b];
          acc[b] = acc[b - 1];
          acc[b - 1] = t;
        }
      if (nacc >= 2 && cands[acc[1]].dbic < DG_CLOSE * cands[acc[0]].dbic) {
        /* each re-simulated with its traces learnt, all side by side */
        char *texts[DG_CLOSE_N] = {0};
        size_t lens[DG_CLOSE_N] = {0};
        double *outs[DG_CLOSE_N] = {0};
        int rc2 = 0;
        for (int a = 0; a < nacc && !rc2; a++) {
          const cand *k = &cands[acc[a]];
          dg_inst set[PR_DIAG_MAX_ADDED + 1]; /* the added ones, refitted with it, and it */
          for (int i = 0; i < D->nadded; i++) {
            set[i] = D->added[i];
            refitted_inst(k, &A, &SH, i, &set[i]);
          }
          dg_inst *in = &set[D->nadded];
          *in = (dg_inst){k->fx, "", {0}, k->fx->var[k->var].text_param, 1};
          memcpy(in->v, k->v, sizeof in->v);
          if (!(texts[a] = dg_text(D, set, D->nadded + 1, &lens[a], e))) rc2 = -1;
          else if (!(outs[a] = malloc(sizeof(double) * (size_t)N)))
            rc2 = bd_err_set(e, NULL, 0, "out of memory");
        }
        if (!rc2) rc2 = dg_learn_many(D, (const char *const *)texts, lens, nacc, outs, e);
        const double rho = rho_of(D, cur, D->tmpS), ne = n_eff(D, rho);
        double bh = INFINITY, walpha = 1;
        int winner = best;
        for (int a = 0; a < nacc && !rc2; a++) {
          cand *k = &cands[acc[a]];
          memcpy(sig, outs[a], sizeof(double) * (size_t)N);
          {
            int np = 0;
            for (int p = 0; p < k->fx->nparam; p++) np += (k->fx->var[k->var].cal >> p) & 1u;
            /* the re-simulated change is a signature too: its amplitude refitted (within the
             * bounds), so that each candidate is judged at its best size, not at the size the
             * quick model gave it */
            for (long i = 0; i < N; i++) res[i] = D->meas[i] - cur[i];
            for (long i = 0; i < N; i++) sig[i] -= cur[i];
            dg_agg(D, res, resS);
            dg_agg(D, sig, sigS);
            double sr = 0, s2 = 0;
            for (long i = 0; i < D->S; i++) {
              sr += sigS[i] * resS[i];
              s2 += sigS[i] * sigS[i];
            }
            const int amp = k->fx->var[k->var].amp, amp2 = k->fx->var[k->var].amp2;
            double alo = 0, ahi = INFINITY;
            if (k->v[amp] > 0) {
              alo = k->lo[amp] / k->v[amp];
              ahi = k->hi[amp] / k->v[amp];
            } else if (k->v[amp] < 0) {
              alo = k->hi[amp] / k->v[amp];
              ahi = k->lo[amp] / k->v[amp];
            }
            if (amp2 >= 0 && k->v[amp2] > 0) ahi = fmin(ahi, k->hi[amp2] / k->v[amp2]);
            const double al = s2 > 0 ? clampd(sr / s2, fmax(alo, 0.25), fmin(ahi, 4)) : 1;
            const double ssh = ss0 - 2 * al * sr + al * al * s2;
            const double h = ne * log(fmax(ssh, 1e-12 * ss0) / ss0) + np * log(ne);
            if (D->o.verbose)
              fprintf(stderr, "diagnose:   close call: %s re-simulated: BIC %+.1f at %.2f times "
                      "its calibrated amplitude\n", k->fx->name, h, al);
            if (h < bh) {
              bh = h;
              winner = acc[a];
              walpha = al;
            }
          }
        }
        for (int a = 0; a < nacc; a++) {
          free(texts[a]);
          free(outs[a]);
        }
        if (rc2) goto done;
        best = winner;
        if (best >= 0 && walpha != 1) { /* its refitted amplitude */
          cand *k = &cands[best];
          const int amp = k->fx->var[k->var].amp, amp2 = k->fx->var[k->var].amp2;
          k->v[amp] = clampd(k->v[amp] * walpha, k->lo[amp], k->hi[amp]);
          if (amp2 >= 0) k->v[amp2] = clampd(k->v[amp2] * walpha, k->lo[amp2], k->hi[amp2]);
        }
      }
    }
    if (best < 0) break;
    /* add it, with the added ones' amplitudes as refitted with it */
    cand *k = &cands[best];
    char first_var[48] = "";        /* a reshaped effect's first probe */
    dg_inst prev_added[PR_DIAG_MAX_ADDED];
    pr_diag_effect prev_rec[PR_DIAG_MAX_ADDED];
    memcpy(prev_added, D->added, sizeof prev_added);
    memcpy(prev_rec, r->added, sizeof prev_rec);
    for (int i = 0; i < k->nrefit; i++) {
      if (k->rs && i == SH.i) {
        const pr_fx_var *nv = &D->added[i].fx->var[k->rs_var];
        if (D->o.verbose)
          fprintf(stderr, "diagnose:   %s refitted with %s at another shape (as the probe "
                  "'%s')\n", D->added[i].fx->name, k->fx->name, nv->label);
        refitted_inst(k, &A, &SH, i, &D->added[i]);
        memcpy(r->added[i].v, k->rs_v, sizeof r->added[i].v);
        r->added[i].cal = nv->cal;
        r->added[i].at_bound = at_bounds(&r->added[i]);
        snprintf(first_var, sizeof first_var, "%s", r->added[i].variant);
        snprintf(r->added[i].variant, sizeof r->added[i].variant, "%s", nv->label);
        continue;
      }
      if (k->refit[i] == 1) continue;
      if (D->o.verbose)
        fprintf(stderr, "diagnose:   %s's amplitude refitted with %s: x %.3f\n",
                D->added[i].fx->name, k->fx->name, k->refit[i]);
      scale_inst(&D->added[i], &A, i, k->refit[i]);
      r->added[i].v[A.amp[i]] *= k->refit[i];
      if (A.amp2[i] >= 0) r->added[i].v[A.amp2[i]] *= k->refit[i];
    }
    dg_inst *in = &D->added[D->nadded];
    *in = (dg_inst){k->fx, "", {0}, k->fx->var[k->var].text_param, 1};
    memcpy(in->v, k->v, sizeof in->v);
    pr_diag_effect *out = &r->added[r->nadded++];
    record(k, out);
    D->nadded++;
    /* re-simulate the model with it, its driver traces learnt again; a load effect was
     * calibrated on what it changes on the measured speed itself: when the re-simulated
     * model's fuel changes otherwise, its amplitude is corrected once by that ratio (the
     * calibration's cheap model for the shape, the learnt one for the size) */
    double pred = 0;
    for (long i = 0; i < N; i++) pred += k->sim[i];
    pred -= fuel_prev;
    double *saved = dg_state_save(D);
    if (!saved) {
      bd_err_set(e, NULL, 0, "out of memory");
      goto done;
    }
    memcpy(res, cur, sizeof(double) * (size_t)N); /* the model before it */
    for (int pass = 0; pass < 2; pass++) {
      /* learnt afresh, as the model before was, so that before and after compare alike */
      if (dg_traces_reset(D, 0, e) ||
          dg_simulate(D, 0, D->added, D->nadded, 1, DG_ILC_ITER, 0, e))
        goto done;
      for (int q = 0; q < D->nf; q++) {
        const dg_file *f = &D->f[q];
        if (f->validation) continue;
        for (long a = 0; a < f->na; a++) cur[f->off + a] = f->after[f->ai[a]];
      }
      double act = -fuel_prev;
      for (long i = 0; i < N; i++) act += cur[i];
      const int amp = k->fx->var[k->var].amp;
      const double ratio = act != 0 ? pred / act : 1;
      if (pass || k->fx->kind != PR_FX_LOAD || !(fabs(ratio - 1) > DG_AMP_TOL) || !(ratio > 0))
        break;
      const double v = clampd(in->v[amp] * ratio, k->lo[amp], k->hi[amp]);
      if (D->o.verbose)
        fprintf(stderr, "diagnose:   %s: re-simulated, fuel changes %.3g g/s-sum against %.3g; "
                "%s %.4g -> %.4g\n", k->fx->name, act, pred, k->fx->param[amp].name,
                in->v[amp] / k->fx->param[amp].scale, v / k->fx->param[amp].scale);
      in->v[amp] = out->v[amp] = v;
    }
    /* re-simulated, it must still fit better (in the fit space: second by second the
     * learnt traces' timing moves the fuel about as much as a small effect does) */
    if (!(ss_of(D, cur, D->tmpS) < ss0)) {
      if (D->o.verbose)
        fprintf(stderr, "diagnose:   %s: re-simulated with its trace learnt, it fits worse "
                "(segments %.4g -> %.4g, samples %.4g -> %.4g); not added\n", k->fx->name, ss0,
                ss_of(D, cur, D->tmpS), ss0_1, ss1_of(D, cur));
      D->nadded--;
      r->nadded--;
      memcpy(D->added, prev_added, sizeof prev_added); /* the refits undone */
      memcpy(r->added, prev_rec, sizeof prev_rec);
      memcpy(cur, res, sizeof(double) * (size_t)N);
      const int rs = dg_state_restore(D, saved, e);
      free(saved);
      if (rs) goto done;
      banned[best] = 1;
      snprintf(k->why, sizeof k->why, "calibrated it explained %.1f %%, but re-simulated with "
               "the driver trace learnt again it fits worse", 100 * k->share);
      memcpy(kept_why[best], k->why, sizeof kept_why[best]);
      for (int x = 0; x < pr_neffects; x++) cand_clear(&cands[x]);
      continue;
    }
    free(saved);
    double m0 = 0, s1 = 0;
    for (long i = 0; i < N; i++) {
      m0 += D->meas[i];
      s1 += cur[i];
    }
    /* its change: the re-simulated one less what the refits changed of the others' */
    double *c = malloc(sizeof(double) * (size_t)N);
    if (!c) {
      bd_err_set(e, NULL, 0, "out of memory");
      goto done;
    }
    double own = s1 - fuel_prev;
    for (long i = 0; i < N; i++) c[i] = cur[i] - res[i];
    for (int j = 0; j < k->nrefit; j++) {
      if (k->rs && j == SH.i) { /* its change: the reshape's */
        double d = 0, sn = 0;
        for (long i = 0; i < N; i++) {
          c[i] -= k->rs_ch[i] - A.contrib[j][i];
          d += k->rs_ch[i] - A.contrib[j][i];
          sn += k->rs_ch[i];
          A.contrib[j][i] = k->rs_ch[i];
        }
        own -= d;
        r->added[j].d_fuel_pct = m0 > 0 ? 100 * sn / m0 : 0;
        snprintf(D->added[j].note, sizeof D->added[j].note, "fuel %+.2f %% (refitted with %s "
                 "at another shape, as the probe '%s'; first calibrated from the probe '%s')",
                 r->added[j].d_fuel_pct, k->fx->name, r->added[j].variant, first_var);
        continue;
      }
      const double f = k->refit[j];
      double sj = 0;
      for (long i = 0; i < N; i++) {
        c[i] -= (f - 1) * A.contrib[j][i];
        sj += A.contrib[j][i];
        A.contrib[j][i] *= f;
      }
      own -= (f - 1) * sj;
      r->added[j].d_fuel_pct *= f;
      if (f != 1)
        snprintf(D->added[j].note, sizeof D->added[j].note, "fuel %+.2f %% (its amplitude "
                 "refitted x %.3f with %s; first calibrated from the probe '%s')",
                 r->added[j].d_fuel_pct, f, k->fx->name, r->added[j].variant);
    }
    A.contrib[A.n] = c;
    A.amp[A.n] = k->fx->var[k->var].amp;
    A.amp2[A.n] = k->fx->var[k->var].amp2;
    A.n++;
    out->explained_pct = 100 * (ss0_1 - ss1_of(D, cur)) / ss_before;
    out->d_fuel_pct = m0 > 0 ? 100 * own / m0 : 0;
    fuel_prev = s1;
    snprintf(in->note, sizeof in->note, "explained %.1f %% of the residual's sum of squares, "
             "fuel %+.2f %% (calibrated from the probe '%s')", out->explained_pct, out->d_fuel_pct,
             k->fx->var[k->var].label);
    for (int x = 0; x < pr_neffects; x++) cand_clear(&cands[x]);
    last_round_valid = 0;
  }
  /* what was not added, and why (from the last round) */
  r->nrejected = 0;
  for (int x = 0; x < pr_neffects; x++) {
    int added = 0;
    for (int i = 0; i < D->nadded; i++) added |= D->added[i].fx == &pr_effects[x];
    if (added || !considered(D, &pr_effects[x])) continue;
    cand *k = &cands[x];
    k->fx = &pr_effects[x];
    if (banned[x]) {
      if (k->var < 0) k->var = 0;
      memcpy(k->why, kept_why[x], sizeof k->why);
    } else if (!last_round_valid) {
      k->var = 0;
      snprintf(k->why, sizeof k->why, "not evaluated (the limit of %d effect%s was reached)",
               maxfx, maxfx == 1 ? "" : "s");
    }
    if (k->var < 0) k->var = 0;
    record(k, &r->rejected[r->nrejected++]);
  }
  r->unexplained_pct = ss_before > 0 ? 100 * ss1_of(D, cur) / ss_before : 0;
  rc = 0;
done:
  for (int x = 0; cands && x < pr_neffects; x++) cand_clear(&cands[x]);
  shapes_free(&SH);
  for (int i = 0; i < A.n; i++) free(A.contrib[i]);
  free(cands);
  free(cur);
  free(res);
  free(sig);
  free(plain0);
  free(sigS);
  free(resS);
  return rc;
}
