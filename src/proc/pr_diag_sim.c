/* pr_diag_sim.c: the vehicle on the measured speed traces: cycle files from the measured runs,
 * diagram texts with effects, parallel simulation jobs, the measurement chain (lag and
 * averaging of the fuel meter) and the simulated fuel on the measured grid. */
#include <assert.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "pr_cycle.h"
#include "pr_diag_int.h"
#include "pr_edit.h"
#include "bd_tmp.h"

/* ---- tests ---------------------------------------------------------------------------------- */

static const char *base_name(const char *p) {
  const char *s = strrchr(p, '/');
  return s ? s + 1 : p;
}

/* Write run r of file f's driver trace (f->u), or with plain the trace its test's driver
 * followed as far as it is known (the measured speed f->vm, or the nominal cycle f->unom for
 * a run learnt from it), as a cycle CSV. */
static int write_trace(pr_diag *D, dg_file *f, int r, const double *y, const char *what,
                       const char *tag, char **dst, bd_err *e);

static int write_cycle(pr_diag *D, dg_file *f, int r, int plain, bd_err *e) {
  const double *y = !plain ? f->u[r] : f->nominal[r] ? f->unom[r] : f->vm[r];
  return write_trace(D, f, r, y,
                     !plain ? "driver trace" : f->nominal[r] ? "nominal cycle" : "measured speed",
                     plain ? "_measured" : "", plain ? &f->plain[r] : &f->cycle[r], e);
}

/* Write trace y of run r of file f as the cycle CSV <tmpdir>/f<k>_run<r><tag>.csv, its path in
 * *dst (registered for removal on the first write). */
static int write_trace(pr_diag *D, dg_file *f, int r, const double *y, const char *what,
                       const char *tag, char **dst, bd_err *e) {
  char path[4200];
  snprintf(path, sizeof path, "%s/f%d_run%d%s.csv", D->tmpdir, (int)(f - D->f), r + 1, tag);
  if (!*dst) bd_tmp_add(path, 0); /* removed on signals too (rewritten under the same name) */
  FILE *o = fopen(path, "w");
  if (!o) return bd_err_set(e, path, 0, "cannot write the trace: %s", strerror(errno));
  fprintf(o, "# %s for %s, run %d (file time %.3f s at t = 0)\ntime[s],speed[m/s]\n", what,
          f->m.path, r + 1, f->m.run[r].t0);
  for (long k = 0; k < f->nu[r]; k++) fprintf(o, "%.9g,%.9g\n", f->tk[r][k], y[k]);
  const int bad = ferror(o);
  if (fclose(o) != 0 || bad) return bd_err_set(e, path, 0, "cannot write the trace");
  free(*dst);
  if (!(*dst = strdup(path))) return bd_err_set(e, NULL, 0, "out of memory");
  return 0;
}

/* y(t) of knots (tk, y), n of them, linear, held at the ends; *k a search hint. */
static double knot_at(const double *tk, const double *y, long n, double t, long *k) {
  if (t <= tk[0]) return y[0];
  if (t >= tk[n - 1]) return y[n - 1];
  while (*k > 0 && tk[*k] > t) (*k)--;
  while (*k + 1 < n - 1 && tk[*k + 1] <= t) (*k)++;
  return y[*k] + (y[*k + 1] - y[*k]) * (t - tk[*k]) / (tk[*k + 1] - tk[*k]);
}

/* The driver trace of run r: a value at each measured sample (knot), linear in between; the
 * first one is the measured speed. A smooth interpolant (Steffen's monotone cubic) of the
 * measured speed on a finer grid was tried and made the replay worse: on the Camry following
 * its own simulated speed, +1.2 % fuel and 0.107 g/s RMSE against -0.3 % and 0.041 g/s. */
static int init_trace(const pr_diag_opts *o, dg_file *f, int r, bd_err *e) {
  const pr_meas_run *run = &f->m.run[r];
  const long n = run->i1 - run->i0 + 1;
  const size_t sz = sizeof(double) * (size_t)n;
  f->u[r] = malloc(sz);
  f->ubest[r] = malloc(sz);
  f->vm[r] = malloc(sz);
  f->u0[r] = malloc(sz);
  f->tk[r] = malloc(sz);
  if (!f->u[r] || !f->ubest[r] || !f->vm[r] || !f->u0[r] || !f->tk[r])
    return bd_err_set(e, NULL, 0, "out of memory");
  f->nu[r] = n;
  for (long j = 0; j < n; j++) {
    f->tk[r][j] = f->m.t[run->i0 + j] - run->t0;
    f->vm[r][j] = f->u[r][j] = f->m.v[run->i0 + j];
  }
  memcpy(f->ubest[r], f->u[r], sz);
  memcpy(f->u0[r], f->u[r], sz);
  f->urms[r] = INFINITY;
  if (run->cycle_ref < 0 || !o->meas.ref_cycles) return 0;
  /* the recognised cycle's nominal speed at the knots: a candidate start for the learning
   * (dg_choose_start) */
  pr_cycle c;
  if (pr_cycle_read(o->meas.ref_cycles[run->cycle_ref], &c, e)) return -1;
  if (!(f->unom[r] = malloc(sz))) {
    pr_cycle_free(&c);
    return bd_err_set(e, NULL, 0, "out of memory");
  }
  long h = 0;
  for (long j = 0; j < n; j++) {
    const double tc = f->m.t[run->i0 + j] - run->cycle_shift_s;
    f->unom[r][j] = tc < -1e-9 || tc > pr_cycle_end_s(&c) + 1e-9
                        ? f->vm[r][j]
                        : knot_at(c.t_s, c.v_mps, c.n, tc, &h);
  }
  pr_cycle_free(&c);
  return 0;
}


static int is_warm(const pr_diag_opts *o, const char *path) {
  for (int i = 0; i < o->nwarm; i++)
    if (!strcmp(o->warm[i], "all") || !strcmp(o->warm[i], path) ||
        !strcmp(base_name(o->warm[i]), base_name(path)))
      return 1;
  return 0;
}

/* Analysis samples: those inside a phase (each once, in time order). */
static int analysis_samples(dg_file *f, bd_err *e) {
  const pr_meas *m = &f->m;
  f->ai = malloc(sizeof(long) * (size_t)m->n);
  f->phase = malloc(sizeof(int) * (size_t)m->n);
  f->arun = malloc(sizeof(int) * (size_t)m->n);
  f->mode = malloc(sizeof(int) * (size_t)m->n);
  f->band = malloc(sizeof(int) * (size_t)m->n);
  f->before = malloc(sizeof(double) * (size_t)m->n);
  f->after = malloc(sizeof(double) * (size_t)m->n);
  if (!f->ai || !f->phase || !f->arun || !f->mode || !f->band || !f->before || !f->after)
    return bd_err_set(e, NULL, 0, "out of memory");
  if (m->w_eng) {
    f->wb = malloc(sizeof(double) * (size_t)m->n);
    f->wa = malloc(sizeof(double) * (size_t)m->n);
    if (!f->wb || !f->wa) return bd_err_set(e, NULL, 0, "out of memory");
  }
  if (m->gear) {
    f->gb = malloc(sizeof(double) * (size_t)m->n);
    f->ga = malloc(sizeof(double) * (size_t)m->n);
    if (!f->gb || !f->ga) return bd_err_set(e, NULL, 0, "out of memory");
  }
  for (long i = 0; i < m->n; i++) {
    if (f->wb) f->wb[i] = f->wa[i] = NAN;
    if (f->gb) f->gb[i] = f->ga[i] = NAN;
  }
  f->na = 0;
  for (long i = 0; i < m->n; i++) {
    f->before[i] = f->after[i] = NAN;
    for (int p = 0; p < m->nphase; p++) {
      const pr_meas_phase *ph = &m->phase[p];
      const pr_meas_run *run = &m->run[ph->run];
      if (i < run->i0 || i > run->i1) continue;
      if (m->t[i] >= ph->t0 - 1e-9 && m->t[i] <= ph->t1 + 1e-9) {
        f->phase[f->na] = p;
        f->arun[f->na] = ph->run;
        f->ai[f->na++] = i;
        break;
      }
    }
  }
  if (f->na < 10)
    return bd_err_set(e, m->path, 0, "fewer than 10 samples inside the phases");
  return 0;
}

int dg_files_read(pr_diag *D, bd_err *e) {
  const pr_diag_opts *o = &D->o;
  const char *tmp = getenv("TMPDIR");
  snprintf(D->tmpdir, sizeof D->tmpdir, "%s/alphasim-diagnose-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!bd_tmp_mkdtemp(D->tmpdir)) {
    int err = errno;
    D->tmpdir[0] = '\0';
    return bd_err_set(e, NULL, 0, "cannot create a temporary directory: %s", strerror(err));
  }
  for (int k = 0; k < o->nfiles + o->nvalidate; k++) {
    const int val = k >= o->nfiles;
    const char *path = val ? o->validate[k - o->nfiles] : o->files[k];
    dg_file *f = &D->f[D->nf++];
    if (pr_meas_read(path, &o->meas, &f->m, e)) return -1;
    f->name = base_name(path);
    f->validation = val;
    f->warm = is_warm(o, path);
    f->lag_s = f->win_s = 0;
    for (int r = 0; r < f->m.nrun; r++)
      if (init_trace(o, f, r, e) || write_cycle(D, f, r, 0, e) || write_cycle(D, f, r, 1, e))
        return -1;
    if (analysis_samples(f, e)) return -1;
  }
  D->N = 0;
  for (int k = 0; k < D->nf; k++)
    if (!D->f[k].validation) {
      D->f[k].off = D->N;
      D->N += D->f[k].na;
    }
  D->meas = malloc(sizeof(double) * (size_t)(D->N ? D->N : 1));
  if (!D->meas) return bd_err_set(e, NULL, 0, "out of memory");
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    for (long a = 0; a < f->na; a++) D->meas[f->off + a] = 1e3 * f->m.fuel[f->ai[a]];
  }
  return 0;
}

void dg_files_free(pr_diag *D) {
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    for (int r = 0; r < PR_MEAS_MAX_RUN; r++) {
      if (f->cycle[r]) {
        unlink(f->cycle[r]);
        bd_tmp_remove(f->cycle[r]);
        free(f->cycle[r]);
      }
      if (f->plain[r]) {
        unlink(f->plain[r]);
        bd_tmp_remove(f->plain[r]);
        free(f->plain[r]);
      }
      free(f->u[r]);
      free(f->ubest[r]);
      free(f->vm[r]);
      free(f->u0[r]);
      free(f->unom[r]);
      free(f->tk[r]);
    }
    free(f->ai);
    free(f->phase);
    free(f->arun);
    free(f->mode);
    free(f->band);
    free(f->before);
    free(f->after);
    free(f->wb);
    free(f->wa);
    free(f->gb);
    free(f->ga);
    pr_meas_free(&f->m);
  }
  if (D->tmpdir[0]) {
    rmdir(D->tmpdir);
    bd_tmp_remove(D->tmpdir);
  }
  free(D->meas);
  free(D->seg);
  free(D->pidx);
  free(D->pw);
  free(D->dtv);
  free(D->mseg);
  free(D->tmpS);
  D->nf = 0;
}

int dg_rewrite_cycles(pr_diag *D, int k, bd_err *e) {
  for (int r = 0; r < D->f[k].m.nrun; r++)
    if (write_cycle(D, &D->f[k], r, 0, e)) return -1;
  return 0;
}

/* ---- diagram texts ---------------------------------------------------------------------------- */

static void fmt_value(char *buf, size_t n, const pr_fx_param *p, double v) {
  snprintf(buf, n, "%.6g", fabs(v) < 1e-9 * p->step ? 0.0 : v / p->scale);
}

/* Insert effect instance `in` named `name`: its block with parameters (written in the units
 * of the library), its inputs and, wired, its outputs. */
static int insert(const pr_diag *D, pr_edit *ed, const dg_inst *in, const char *name,
                  bd_err *e) {
  const pr_effect *fx = in->fx;
  const char *pn[PR_FX_MAXP + 3], *pv[PR_FX_MAXP + 3], *pu[PR_FX_MAXP + 3];
  char vals[PR_FX_MAXP][32], tname[32], tval[32];
  int k = 0;
  for (int p = 0; p < fx->nparam; p++) {
    fmt_value(vals[p], sizeof vals[p], &fx->param[p], in->v[p]);
    pn[k] = fx->param[p].name;
    pv[k] = vals[p];
    pu[k++] = fx->param[p].unit[0] ? fx->param[p].unit : NULL;
  }
  if (in->text_param) {
    const char *eq = strchr(in->text_param, '=');
    assert(eq);
    snprintf(tname, sizeof tname, "%.*s", (int)(eq - in->text_param), in->text_param);
    snprintf(tval, sizeof tval, "%s", eq + 1);
    pn[k] = tname;
    pv[k] = tval;
    pu[k++] = NULL;
  }
  if (fx->soak) {
    pn[k] = "soak";
    pv[k] = "soak";
    pu[k++] = NULL;
  }
  pn[k] = pv[k] = pu[k] = NULL;
  return pr_effect_insert(ed, D->vehicle_inst, fx, name, pn, pv, pu, in->wired, e);
}

int dg_insert(const pr_diag *D, pr_edit *ed, const dg_inst *in, bd_err *e) {
  char name[64];
  if (in->name[0])
    snprintf(name, sizeof name, "%s", in->name);
  else if (pr_edit_unique_name(ed, in->fx->name, name, sizeof name))
    return bd_err_set(e, D->o.vehicle, 0, "no free block name for effect '%s'", in->fx->name);
  return insert(D, ed, in, name, e);
}

char *dg_text(const pr_diag *D, const dg_inst *in, int n, size_t *len, bd_err *e) {
  pr_edit *ed = pr_edit_open(D->o.vehicle, e);
  if (!ed) return NULL;
  char *text = NULL;
  if (pr_edit_param(ed, "soak", "43200", "s", "engine-off time before the run (diagnose)", e))
    goto done;
  for (int i = 0; i < n; i++)
    if (dg_insert(D, ed, &in[i], e)) goto done;
  text = pr_edit_text(ed, len, e);
done:
  pr_edit_free(ed);
  return text;
}

/* ---- jobs ------------------------------------------------------------------------------------ */

dg_job *dg_jobs_for(pr_diag *D, int validation, const char *text, size_t len,
                    const char *const *watch, int nwatch, int keep, int plain, int *n) {
  int cnt = 0;
  for (int k = 0; k < D->nf; k++)
    if (D->f[k].validation == validation) cnt += D->f[k].m.nrun;
  dg_job *jobs = calloc((size_t)(cnt ? cnt : 1), sizeof *jobs);
  if (!jobs) return NULL;
  int j = 0;
  for (int k = 0; k < D->nf; k++) {
    if (D->f[k].validation != validation) continue;
    for (int r = 0; r < D->f[k].m.nrun; r++, j++) {
      dg_job *jb = &jobs[j];
      jb->D = D;
      jb->text = text;
      jb->len = len;
      jb->file = k;
      jb->run = r;
      jb->keep = keep;
      jb->plain = plain;
      assert(nwatch <= PR_MAX_WATCH);
      jb->nwatch = nwatch;
      for (int w = 0; w < nwatch; w++) snprintf(jb->watch[w], sizeof jb->watch[w], "%s", watch[w]);
    }
  }
  *n = cnt;
  return jobs;
}

void dg_job_free(dg_job *j) {
  free(j->sim);
  j->sim = NULL;
  free(j->weng);
  free(j->gear);
  j->weng = j->gear = NULL;
  for (int w = 0; w < PR_MAX_WATCH; w++) {
    free(j->probe[w]);
    j->probe[w] = NULL;
  }
  pr_run_free(&j->out);
}

/* The run's soak: the first run of a test is cold unless --warm, later ones the measured
 * engine-off time. */
static double run_soak(const dg_file *f, int r) {
  if (r == 0) return f->warm ? 0 : DG_COLD_SOAK_S;
  return f->m.run[r].soak_s >= 0 ? f->m.run[r].soak_s : DG_COLD_SOAK_S;
}

/* Cumulative fuel (kg) at time t (linear between steps), with a search hint. */
static double cum_at(const double *t, const double *y, long n, double ts, long *k) {
  if (ts <= t[0]) return y[0];
  if (ts >= t[n - 1]) return y[n - 1];
  while (*k > 0 && t[*k] > ts) (*k)--;
  while (*k + 1 < n - 1 && t[*k + 1] <= ts) (*k)++;
  const double f = (ts - t[*k]) / (t[*k + 1] - t[*k]);
  return y[*k] + f * (y[*k + 1] - y[*k]);
}

/* The meter's reading at run time ts of a cumulative quantity y (kg): the average over the
 * window [ts - lag - win, ts - lag], or the rate at ts - lag for win 0; g/s. */
static double meter(const double *t, const double *y, long n, double ts, double lag, double win,
                    long *k) {
  const double tb = ts - lag;
  if (win > 1e-9) {
    long k0 = *k;
    const double a = cum_at(t, y, n, tb - win, &k0);
    const double b = cum_at(t, y, n, tb, k);
    return 1e3 * (b - a) / win;
  }
  const double h = t[1] - t[0];
  long k0 = *k;
  const double a = cum_at(t, y, n, tb - h, &k0);
  const double b = cum_at(t, y, n, tb + h, k);
  return 1e3 * (b - a) / (2 * h);
}

/* Resample a job's run onto its samples with the file's chain. */
void dg_resample(const pr_diag *D, dg_job *j) {
  const dg_file *f = &D->f[j->file];
  const pr_meas_run *run = &f->m.run[j->run];
  const pr_trace *tr = &j->out.tr;
  const long ns = run->i1 - run->i0 + 1;
  free(j->sim);
  j->sim = malloc(sizeof(double) * (size_t)ns);
  double *acc = NULL;
  if (j->nwatch) acc = malloc(sizeof(double) * (size_t)tr->n);
  if (!j->sim || (j->nwatch && !acc)) {
    j->rc = bd_err_set(&j->err, NULL, 0, "out of memory");
    free(acc);
    return;
  }
  long k = 0;
  for (long i = 0; i < ns; i++)
    j->sim[i] = meter(tr->t, tr->m_fuel, tr->n, f->m.t[run->i0 + i] - run->t0, f->lag_s,
                      f->win_s, &k);
  /* the optional channels, as sampled (no meter chain) */
  if (f->m.w_eng && !j->weng && (j->weng = malloc(sizeof(double) * (size_t)ns)))
    for (long i = 0; i < ns; i++)
      j->weng[i] = pr_trace_at(tr, tr->w_eng, f->m.t[run->i0 + i] - run->t0);
  if (f->m.gear && !j->gear && (j->gear = malloc(sizeof(double) * (size_t)ns)))
    for (long i = 0; i < ns; i++) { /* the engaged gear at the sample's step */
      const double t = f->m.t[run->i0 + i] - run->t0;
      long a = 0, b = tr->n - 1;
      while (b - a > 1) {
        const long c = (a + b) / 2;
        if (tr->t[c] <= t) a = c;
        else b = c;
      }
      j->gear[i] = tr->gear[a];
    }
  for (int w = 0; w < j->nwatch; w++) {
    /* the fuel the probe would add: integral of fuel rate x probe output */
    const double *u = j->out.watch[w];
    acc[0] = 0;
    for (long s = 0; s + 1 < tr->n; s++)
      acc[s + 1] = acc[s] + (tr->m_fuel[s + 1] - tr->m_fuel[s]) * 0.5 * (u[s] + u[s + 1]);
    free(j->probe[w]);
    j->probe[w] = malloc(sizeof(double) * (size_t)ns);
    if (!j->probe[w]) {
      j->rc = bd_err_set(&j->err, NULL, 0, "out of memory");
      break;
    }
    k = 0;
    for (long i = 0; i < ns; i++)
      j->probe[w][i] = meter(tr->t, acc, tr->n, f->m.t[run->i0 + i] - run->t0, f->lag_s,
                             f->win_s, &k);
  }
  free(acc);
}

void dg_scatter(const pr_diag *D, const dg_job *j, const double *src, double *dst) {
  const pr_meas_run *run = &D->f[j->file].m.run[j->run];
  for (long i = run->i0; i <= run->i1; i++) dst[i] = src[i - run->i0];
}

static void job_exec(dg_job *j) {
  const pr_diag *D = j->D;
  const dg_file *f = &D->f[j->file];
  const pr_meas_run *run = &f->m.run[j->run];
  const char *set[64];
  char soak[64];
  int ns = 0;
  for (int i = 0; i < D->o.nset && ns < 62; i++) set[ns++] = D->o.set[i];
  snprintf(soak, sizeof soak, "soak=%.17g", run_soak(f, j->run));
  set[ns++] = soak;
  pr_vehicle v = {D->o.vehicle, D->o.registry, set, ns, NULL, j->text, j->len};
  v.max_steps = D->o.max_steps;
  const double stop = run->t1 - run->t0;
  pr_model *pm = pr_model_load(&v, j->cycle   ? j->cycle
                                   : j->plain ? f->plain[j->run]
                                              : f->cycle[j->run],
                               stop,
                               &j->err);
  if (!pm) {
    j->rc = -1;
    return;
  }
  for (int w = 0; w < j->nwatch; w++)
    if (pr_model_watch(pm, j->watch[w], &j->err) < 0) {
      j->rc = -1;
      pr_model_free(pm);
      return;
    }
  j->rc = pr_model_run(pm, stop, 0, stop, NULL, &j->out, &j->err);
  pr_model_free(pm);
  if (j->rc) return;
  if (!j->keep) {
    dg_resample(D, j);
    pr_run_free(&j->out);
  }
}

typedef struct pool {
  pthread_mutex_t mu;
  void (*fn)(void *ctx, int i);
  void *ctx;
  int n, next;
} pool;

static void *worker(void *arg) {
  pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->mu);
    const int i = p->next < p->n ? p->next++ : -1;
    pthread_mutex_unlock(&p->mu);
    if (i < 0) return NULL;
    p->fn(p->ctx, i);
  }
}

void dg_par_for(int n, int threads, void (*fn)(void *ctx, int i), void *ctx) {
  pool p = {PTHREAD_MUTEX_INITIALIZER, fn, ctx, n, 0};
  const int nt = threads < n ? threads : n;
  pthread_t th[16];
  int started = 0;
  for (int i = 1; i < nt && i < 16; i++)
    if (pthread_create(&th[started], NULL, worker, &p) == 0) started++;
  worker(&p); /* this thread works too */
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
}

static void job_at(void *ctx, int i) { job_exec(&((dg_job *)ctx)[i]); }

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int dg_run(pr_diag *D, dg_job *jobs, int n, bd_err *e) { return dg_run_n(D, jobs, n, 0, e); }

int dg_run_n(pr_diag *D, dg_job *jobs, int n, int threads, bd_err *e) {
  const double t0 = wall_s();
  if (threads <= 0 || threads > D->jobs) threads = D->jobs;
  dg_par_for(n, threads, job_at, jobs);
  D->sims += n;
  if (D->o.verbose > 1)
    fprintf(stderr, "diagnose: %d simulation%s in %.2f s\n", n, n == 1 ? "" : "s", wall_s() - t0);
  for (int i = 0; i < n; i++)
    if (jobs[i].rc) {
      *e = jobs[i].err;
      if (!e->set) bd_err_set(e, D->o.vehicle, 0, "simulation failed");
      return -1;
    }
  return 0;
}

/* ---- the driver's trace: iterative learning control ------------------------------------------ */

/* ILC update (Arimoto's P-type law with a phase lead; Bristow, Tharayil and Alleyne, IEEE
 * Control Systems 26(3), 2006) on the knots: u_j += gain e(t_j + lead), e the measured minus
 * the simulated speed. The trace stays a function of the measured samples (no finer
 * detail for the law to amplify). Gain and lead chosen on the Camry following its own
 * simulated speed over the UDDS: the speed error falls from 0.38 to 0.06 mph RMS in four
 * updates and the fuel to within 0.2 % (doc/diagnose.md); the best trace is kept. */
#define ILC_GAIN 0.8
#define ILC_LEAD_S 0.5

int dg_ilc_update(pr_diag *D, const dg_job *jobs, int n, int update, int *last_best,
                  bd_err *e) {
  *last_best = 1;
  for (int q = 0; q < n; q++) {
    const dg_job *j = &jobs[q];
    dg_file *f = &D->f[j->file];
    const int r = j->run;
    const pr_trace *tr = &j->out.tr;
    const long nu = f->nu[r];
    const double *tk = f->tk[r], *vm = f->vm[r];
    double *err = malloc(sizeof(double) * (size_t)nu);
    if (!err) return bd_err_set(e, NULL, 0, "out of memory");
    double ss = 0;
    for (long i = 0; i < nu; i++) {
      err[i] = vm[i] - pr_trace_at(tr, tr->v, tk[i]);
      ss += err[i] * err[i];
    }
    const double rms = sqrt(ss / (double)nu);
    if (rms < f->urms[r]) { /* this trace is the best so far */
      f->urms[r] = rms;
      memcpy(f->ubest[r], f->u[r], sizeof(double) * (size_t)nu);
    } else {
      *last_best = 0;
    }
    if (D->o.verbose)
      fprintf(stderr, "diagnose: %s run %d: speed error %.3f mph RMS\n", f->name, r + 1,
              rms / PR_M_PER_S_PER_MPH);
    if (update) {
      /* the knots' errors, linear in between, read lead later: with 1 Hz knots the mean of
       * neighbours, a low-pass that keeps the law stable */
      long k = 0;
      for (long i = 0; i < nu; i++) {
        const double u = f->u[r][i] + ILC_GAIN * knot_at(tk, err, nu, tk[i] + ILC_LEAD_S, &k);
        /* at rest the driver holds the brake: the trace stays at the measured 0 */
        f->u[r][i] = vm[i] < DG_REST_MPS ? vm[i] : u > 0 ? u : 0;
      }
    }
    free(err);
  }
  return 0;
}

/* Use the best traces found. */
int dg_ilc_finish(pr_diag *D, int validation, bd_err *e) {
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    if (f->validation != validation) continue;
    for (int r = 0; r < f->m.nrun; r++) {
      memcpy(f->u[r], f->ubest[r], sizeof(double) * (size_t)f->nu[r]);
      f->urms[r] = INFINITY; /* a later model learns afresh from here */
    }
    if (dg_rewrite_cycles(D, k, e)) return -1;
  }
  return 0;
}

/* ---- the measurement chain ------------------------------------------------------------------ */

/* Correlation of measured and simulated fuel over the analysis samples of file f for a chain
 * (lag, win), with the runs' kept traces. */
static double chain_corr(const pr_diag *D, const dg_file *f, const dg_job *jobs, int n,
                         double lag, double win) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  long cnt = 0;
  for (int q = 0; q < n; q++) {
    const dg_job *j = &jobs[q];
    if (&D->f[j->file] != f) continue;
    const pr_meas_run *run = &f->m.run[j->run];
    const pr_trace *tr = &j->out.tr;
    long k = 0;
    for (long a = 0; a < f->na; a++) {
      const long i = f->ai[a];
      if (i < run->i0 || i > run->i1) continue;
      const double x = 1e3 * f->m.fuel[i];
      const double y = meter(tr->t, tr->m_fuel, tr->n, f->m.t[i] - run->t0, lag, win, &k);
      sx += x;
      sy += y;
      sxx += x * x;
      syy += y * y;
      sxy += x * y;
      cnt++;
    }
  }
  if (cnt < 3) return 0;
  const double cxy = sxy - sx * sy / cnt, cxx = sxx - sx * sx / cnt, cyy = syy - sy * sy / cnt;
  return cxx > 0 && cyy > 0 ? cxy / sqrt(cxx * cyy) : 0;
}

/* Chain search ranges (assumption: fuel meters of chassis-dyno test cells read 0-2 s averages
 * up to a few seconds late; the search covers -2..6 s so a misaligned file shows). */
#define LAG_MIN -2.0
#define LAG_MAX 6.0

void dg_chain_estimate(pr_diag *D, dg_job *jobs, int n) {
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    int used = 0;
    for (int q = 0; q < n; q++) used |= jobs[q].file == k;
    if (!used) continue;
    const double dt = f->m.dt_s > 0 ? f->m.dt_s : 1;
    const double wins[] = {0, 0.5 * dt, dt, 2 * dt};
    double best = -2, bl = 0, bw = dt;
    for (int w = 0; w < 4; w++)
      for (double lag = LAG_MIN; lag <= LAG_MAX + 1e-9; lag += 0.1) {
        const double c = chain_corr(D, f, jobs, n, lag, wins[w]);
        if (c > best + 1e-12) {
          best = c;
          bl = lag;
          bw = wins[w];
        }
      }
    /* refine the lag to 0.01 s */
    double lo = bl - 0.1, hi = bl + 0.1;
    for (double lag = lo; lag <= hi + 1e-9; lag += 0.01) {
      const double c = chain_corr(D, f, jobs, n, lag, bw);
      if (c > best + 1e-12) {
        best = c;
        bl = lag;
      }
    }
    f->lag_s = bl;
    f->win_s = bw;
  }
  for (int q = 0; q < n; q++) dg_resample(D, &jobs[q]);
}

/* ---- can the vehicle follow the trace? ------------------------------------------------------- */

int dg_check_follow(const pr_diag *D, const dg_job *jobs, int n, bd_err *e) {
  for (int q = 0; q < n; q++) {
    const dg_job *j = &jobs[q];
    const dg_file *f = &D->f[j->file];
    const pr_trace *tr = &j->out.tr;
    /* the driver's speed against the measured trace: outside 2 mph below the trace for more
     * than 5 s in a row (assumption: well beyond the EPA tolerance's 2 s excursions) */
    double since = NAN;
    for (long s = 0; s < tr->n; s++) {
      if (tr->t[s] < 0) continue;
      const double d = tr->v_target[s] - tr->v[s];
      if (d > 2.0 * PR_M_PER_S_PER_MPH) {
        if (isnan(since)) since = tr->t[s];
        if (tr->t[s] - since > 5.0) {
          const pr_meas_run *run = &f->m.run[j->run];
          long i = run->i0;
          while (i < run->i1 && f->m.t[i] - run->t0 < since) i++;
          return bd_err_set(e, f->m.path, f->m.line[i],
                            "the vehicle cannot follow the measured speed from t = %.0f s "
                            "(measured %.1f mph, simulated %.1f mph %.0f s later): check the "
                            "speed column and its unit, and that the vehicle is the tested one",
                            f->m.t[i], tr->v_target[s] / PR_M_PER_S_PER_MPH,
                            tr->v[s] / PR_M_PER_S_PER_MPH, tr->t[s] - since);
        }
      } else {
        since = NAN;
      }
    }
  }
  return 0;
}

/* ---- a model on the tests, with its driver traces learnt ------------------------------------- */

/* Speed error of a kept job's run against the measured speed at the knots, m/s RMS. */
static double speed_rms(const pr_diag *D, const dg_job *j) {
  const dg_file *f = &D->f[j->file];
  const long nu = f->nu[j->run];
  double ss = 0;
  for (long i = 0; i < nu; i++) {
    const double d = f->vm[j->run][i] - pr_trace_at(&j->out.tr, j->out.tr.v, f->tk[j->run][i]);
    ss += d * d;
  }
  return sqrt(ss / (double)nu);
}

/* A test driven on a known cycle by a driver like the model's (a test made by a model, or a
 * robot driver) is reproduced best by the model's own driver on the nominal cycle: its gear
 * and lockup decisions then repeat, where a trace learnt from the achieved speed leaves the
 * demand, and so the shifts, slightly different. A human driver's test is followed more
 * closely from the measured speed itself. Both starts are run and the closer one is kept. */
int dg_choose_start(pr_diag *D, int validation, const char *text, size_t len, bd_err *e) {
  int any = 0;
  for (int k = 0; k < D->nf; k++)
    for (int r = 0; r < D->f[k].m.nrun; r++)
      any |= D->f[k].validation == validation && D->f[k].unom[r] != NULL;
  if (!any) return 0;
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    if (f->validation != validation) continue;
    for (int r = 0; r < f->m.nrun; r++)
      if (f->unom[r]) memcpy(f->u[r], f->unom[r], sizeof(double) * (size_t)f->nu[r]);
    if (dg_rewrite_cycles(D, k, e)) return -1;
  }
  int na = 0, nb = 0, rc = -1;
  dg_job *a = dg_jobs_for(D, validation, text, len, NULL, 0, 1, 0, &na);
  dg_job *b = dg_jobs_for(D, validation, text, len, NULL, 0, 1, 1, &nb);
  dg_job *all = a && b ? calloc((size_t)(na + nb), sizeof *all) : NULL;
  if (!all) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  memcpy(all, a, sizeof *a * (size_t)na);
  memcpy(all + na, b, sizeof *b * (size_t)nb);
  if (dg_run(D, all, na + nb, e)) goto done;
  for (int q = 0; q < na; q++) {
    if (all[q].rc || all[na + q].rc) { /* the caller's own run reports a failure */
      continue;
    }
    dg_file *f = &D->f[all[q].file];
    const int r = all[q].run;
    if (!f->unom[r]) continue;
    const double rn = speed_rms(D, &all[q]), rm = speed_rms(D, &all[na + q]);
    f->nominal[r] = rn < rm;
    const double *u0 = f->nominal[r] ? f->unom[r] : f->vm[r];
    memcpy(f->u0[r], u0, sizeof(double) * (size_t)f->nu[r]);
    if (f->nominal[r] && write_cycle(D, f, r, 1, e)) goto done;
    if (D->o.verbose)
      fprintf(stderr,
              "diagnose: %s run %d: the model on the nominal %s drives %.3f mph RMS off the "
              "measured speed, on the measured speed %.3f: learning starts from the %s\n",
              f->name, r + 1, f->m.run[r].cycle, rn / PR_M_PER_S_PER_MPH,
              rm / PR_M_PER_S_PER_MPH, rn < rm ? "nominal cycle" : "measured speed");
  }
  rc = 0;
done:
  for (int q = 0; all && q < na + nb; q++) dg_job_free(&all[q]);
  free(all);
  free(a);
  free(b);
  if (!rc)
    for (int k = 0; k < D->nf && !rc; k++) {
      dg_file *f = &D->f[k];
      if (f->validation != validation) continue;
      for (int r = 0; r < f->m.nrun; r++)
        memcpy(f->u[r], f->u0[r], sizeof(double) * (size_t)f->nu[r]);
      rc = dg_rewrite_cycles(D, k, e);
    }
  return rc;
}


int dg_simulate(pr_diag *D, int validation, const dg_inst *insts, int ninsts, int after,
                int iters, int first, bd_err *e) {
  size_t len = 0;
  char *text = dg_text(D, insts, ninsts, &len, e);
  if (!text) return -1;
  int n = 0, rc = -1;
  dg_job *jobs = NULL;
  if (first && iters > 0 && dg_choose_start(D, validation, text, len, e)) goto done;
  const int keep = first || iters > 0;
  jobs = dg_jobs_for(D, validation, text, len, NULL, 0, keep, 0, &n);
  if (!jobs) {
    bd_err_set(e, NULL, 0, "out of memory");
    goto done;
  }
  if (dg_run(D, jobs, n, e)) goto done;
  if (first && dg_check_follow(D, jobs, n, e)) goto done;
  /* learn the driver trace that makes the model drive the measured speed */
  for (int it = 0; it <= iters && iters > 0; it++) {
    int last_best = 0;
    if (dg_ilc_update(D, jobs, n, it < iters, &last_best, e)) goto done;
    if (it == iters && last_best) break; /* the traces just run are the best */
    for (int j = 0; j < n; j++) dg_job_free(&jobs[j]);
    free(jobs);
    jobs = NULL;
    if (it == iters) {
      if (dg_ilc_finish(D, validation, e)) goto done;
    } else {
      for (int k = 0; k < D->nf; k++)
        if (D->f[k].validation == validation && dg_rewrite_cycles(D, k, e)) goto done;
    }
    if (!(jobs = dg_jobs_for(D, validation, text, len, NULL, 0, 1, 0, &n))) {
      bd_err_set(e, NULL, 0, "out of memory");
      goto done;
    }
    if (dg_run(D, jobs, n, e)) goto done;
    if (it == iters) break;
  }
  if (iters > 0) /* the best traces are now the files' own (for later models) */
    for (int k = 0; k < D->nf; k++)
      if (D->f[k].validation == validation)
        for (int r = 0; r < D->f[k].m.nrun; r++) D->f[k].urms[r] = INFINITY;
  if (first) dg_chain_estimate(D, jobs, n);
  else if (keep)
    for (int j = 0; j < n; j++) dg_resample(D, &jobs[j]);
  for (int j = 0; j < n; j++) {
    if (jobs[j].rc) {
      *e = jobs[j].err;
      goto done;
    }
    dg_file *f = &D->f[jobs[j].file];
    dg_scatter(D, &jobs[j], jobs[j].sim, after ? f->after : f->before);
    if (jobs[j].weng) dg_scatter(D, &jobs[j], jobs[j].weng, after ? f->wa : f->wb);
    if (jobs[j].gear) dg_scatter(D, &jobs[j], jobs[j].gear, after ? f->ga : f->gb);
  }
  rc = 0;
done:
  for (int j = 0; jobs && j < n; j++) dg_job_free(&jobs[j]);
  free(jobs);
  free(text);
  return rc;
}

/* ---- saving the learnt traces and the after samples (to undo an effect) -------------------- */

double *dg_state_save(const pr_diag *D) {
  long n = 0;
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    n += f->m.n * (1 + (f->wa != NULL) + (f->ga != NULL));
    for (int r = 0; r < f->m.nrun; r++) n += f->nu[r];
  }
  double *b = malloc(sizeof(double) * (size_t)(n ? n : 1)), *p = b;
  if (!b) return NULL;
  for (int k = 0; k < D->nf; k++) {
    const dg_file *f = &D->f[k];
    if (f->validation) continue;
    memcpy(p, f->after, sizeof(double) * (size_t)f->m.n);
    p += f->m.n;
    if (f->wa) memcpy(p, f->wa, sizeof(double) * (size_t)f->m.n), p += f->m.n;
    if (f->ga) memcpy(p, f->ga, sizeof(double) * (size_t)f->m.n), p += f->m.n;
    for (int r = 0; r < f->m.nrun; r++) {
      memcpy(p, f->u[r], sizeof(double) * (size_t)f->nu[r]);
      p += f->nu[r];
    }
  }
  return b;
}

int dg_state_restore(pr_diag *D, const double *b, bd_err *e) {
  const double *p = b;
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    if (f->validation) continue;
    memcpy(f->after, p, sizeof(double) * (size_t)f->m.n);
    p += f->m.n;
    if (f->wa) memcpy(f->wa, p, sizeof(double) * (size_t)f->m.n), p += f->m.n;
    if (f->ga) memcpy(f->ga, p, sizeof(double) * (size_t)f->m.n), p += f->m.n;
    for (int r = 0; r < f->m.nrun; r++) {
      memcpy(f->u[r], p, sizeof(double) * (size_t)f->nu[r]);
      p += f->nu[r];
    }
    if (dg_rewrite_cycles(D, k, e)) return -1;
  }
  return 0;
}

int dg_traces_reset(pr_diag *D, int validation, bd_err *e) {
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    if (f->validation != validation) continue;
    for (int r = 0; r < f->m.nrun; r++) {
      memcpy(f->u[r], f->u0[r], sizeof(double) * (size_t)f->nu[r]);
      f->urms[r] = INFINITY;
    }
    if (dg_rewrite_cycles(D, k, e)) return -1;
  }
  return 0;
}

void dg_after_is_before(pr_diag *D, int validation) {
  for (int k = 0; k < D->nf; k++) {
    dg_file *f = &D->f[k];
    if (f->validation != validation) continue;
    const size_t n = sizeof(double) * (size_t)f->m.n;
    memcpy(f->after, f->before, n);
    if (f->wa) memcpy(f->wa, f->wb, n);
    if (f->ga) memcpy(f->ga, f->gb, n);
  }
}

/* ---- several models learnt side by side ------------------------------------------------------ */

/* One model's learning in dg_learn_many: its traces per calibration job (the jobs' order). */
typedef struct lrn {
  dg_job *jobs;
  int n;
  double **u, **ub, *rms;  /* trace, best trace and its speed error per job */
  char **path;             /* its cycle files */
  int active;              /* its jobs are to be run (again) */
} lrn;

/* Exchange model l's traces with the files' own. */
static void lrn_swap(pr_diag *D, lrn *l) {
  for (int j = 0; j < l->n; j++) {
    dg_file *f = &D->f[l->jobs[j].file];
    const int r = l->jobs[j].run;
    double *tu = f->u[r], *tb = f->ubest[r], tr = f->urms[r];
    f->u[r] = l->u[j], f->ubest[r] = l->ub[j], f->urms[r] = l->rms[j];
    l->u[j] = tu, l->ub[j] = tb, l->rms[j] = tr;
  }
}

/* dg_ilc_update on model l's traces: they stand in for the files' own while it runs. */
static int lrn_update(pr_diag *D, lrn *l, int update, int *last_best, bd_err *e) {
  lrn_swap(D, l);
  const int rc = dg_ilc_update(D, l->jobs, l->n, update, last_best, e);
  lrn_swap(D, l); /* and back */
  return rc;
}

static int lrn_write(pr_diag *D, lrn *l, int v, int best, bd_err *e) {
  char tag[32];
  snprintf(tag, sizeof tag, "_model%d", v + 1);
  for (int j = 0; j < l->n; j++) {
    dg_file *f = &D->f[l->jobs[j].file];
    if (write_trace(D, f, l->jobs[j].run, best ? l->ub[j] : l->u[j], "driver trace", tag,
                    &l->path[j], e))
      return -1;
    l->jobs[j].cycle = l->path[j];
  }
  return 0;
}

/* Run the jobs of every active model together. */
static int lrn_run(pr_diag *D, lrn *L, int V, bd_err *e) {
  int total = 0;
  for (int v = 0; v < V; v++) total += L[v].active ? L[v].n : 0;
  if (!total) return 0;
  dg_job *all = malloc(sizeof *all * (size_t)total);
  if (!all) return bd_err_set(e, NULL, 0, "out of memory");
  int k = 0;
  for (int v = 0; v < V; v++)
    for (int j = 0; L[v].active && j < L[v].n; j++) all[k++] = L[v].jobs[j];
  const int rc = dg_run(D, all, total, e);
  k = 0;
  for (int v = 0; v < V; v++)
    for (int j = 0; L[v].active && j < L[v].n; j++) L[v].jobs[j] = all[k++];
  free(all);
  return rc;
}

int dg_learn_many(pr_diag *D, const char *const *text, const size_t *len, int V, double **out,
                  bd_err *e) {
  lrn *L = calloc((size_t)(V > 0 ? V : 1), sizeof *L);
  if (!L) return bd_err_set(e, NULL, 0, "out of memory");
  int rc = -1;
  const int iters = DG_ILC_ITER;
  for (int v = 0; v < V; v++) {
    lrn *l = &L[v];
    if (!(l->jobs = dg_jobs_for(D, 0, text[v], len[v], NULL, 0, 1, 0, &l->n))) goto oom;
    const size_t m = (size_t)(l->n ? l->n : 1);
    l->u = calloc(m, sizeof *l->u);
    l->ub = calloc(m, sizeof *l->ub);
    l->rms = calloc(m, sizeof *l->rms);
    l->path = calloc(m, sizeof *l->path);
    if (!l->u || !l->ub || !l->rms || !l->path) goto oom;
    for (int j = 0; j < l->n; j++) { /* learning starts where the model before's did */
      const dg_file *f = &D->f[l->jobs[j].file];
      const int r = l->jobs[j].run;
      l->u[j] = malloc(sizeof(double) * (size_t)f->nu[r]);
      l->ub[j] = malloc(sizeof(double) * (size_t)f->nu[r]);
      if (!l->u[j] || !l->ub[j]) goto oom;
      memcpy(l->u[j], f->u0[r], sizeof(double) * (size_t)f->nu[r]);
      memcpy(l->ub[j], f->u0[r], sizeof(double) * (size_t)f->nu[r]);
      l->rms[j] = INFINITY;
    }
    if (lrn_write(D, l, v, 0, e)) goto done;
    l->active = 1;
  }
  if (lrn_run(D, L, V, e)) goto done;
  /* as dg_simulate: update after each run; after the last, the best trace's run */
  for (int it = 0; it <= iters; it++) {
    for (int v = 0; v < V; v++) {
      lrn *l = &L[v];
      if (!l->active) continue;
      int last_best = 0;
      if (lrn_update(D, l, it < iters, &last_best, e)) goto done;
      if (it == iters && last_best) { /* the traces just run are the best */
        l->active = 0;
        continue;
      }
      for (int j = 0; j < l->n; j++) dg_job_free(&l->jobs[j]);
      free(l->jobs);
      const int n0 = l->n;
      if (!(l->jobs = dg_jobs_for(D, 0, text[v], len[v], NULL, 0, 1, 0, &l->n))) {
        l->n = n0; /* its traces are freed below */
        goto oom;
      }
      assert(l->n == n0);
      if (lrn_write(D, l, v, it == iters, e)) goto done;
    }
    if (lrn_run(D, L, V, e)) goto done;
  }
  for (int v = 0; v < V; v++) {
    lrn *l = &L[v];
    for (int j = 0; j < l->n; j++) {
      if (l->jobs[j].rc) {
        *e = l->jobs[j].err;
        goto done;
      }
      dg_resample(D, &l->jobs[j]);
    }
    for (int k = 0; k < D->nf; k++) {
      const dg_file *f = &D->f[k];
      if (f->validation) continue;
      for (long a = 0; a < f->na; a++)
        for (int j = 0; j < l->n; j++)
          if (l->jobs[j].file == k && l->jobs[j].run == f->arun[a]) {
            out[v][f->off + a] = l->jobs[j].sim[f->ai[a] - f->m.run[f->arun[a]].i0];
            break;
          }
    }
  }
  rc = 0;
  goto done;
oom:
  bd_err_set(e, NULL, 0, "out of memory");
done:
  for (int v = 0; v < V; v++) {
    lrn *l = &L[v];
    for (int j = 0; j < l->n; j++) {
      if (l->jobs) dg_job_free(&l->jobs[j]);
      if (l->u) free(l->u[j]);
      if (l->ub) free(l->ub[j]);
      if (l->path && l->path[j]) {
        unlink(l->path[j]);
        bd_tmp_remove(l->path[j]);
        free(l->path[j]);
      }
    }
    free(l->jobs);
    free(l->u);
    free(l->ub);
    free(l->rms);
    free(l->path);
  }
  free(L);
  return rc;
}
