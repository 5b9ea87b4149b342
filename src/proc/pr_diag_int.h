/* pr_diag_int.h: internals of the measured-data loop shared by pr_diag*.c: tests, simulation
 * jobs on the measured traces, the measured grid, effect instances. */
#ifndef PR_DIAG_INT_H
#define PR_DIAG_INT_H

#include "pr_diag.h"
#include "pr_run.h"

/* Cold soak of a test that starts cold, s (40 CFR 86.132: 12 to 36 h before an FTP). */
#define DG_COLD_SOAK_S 43200.0
/* Phase totals in the fit space: weight DG_PHASE_W / sqrt(segments in the phase), so that a
 * uniform bias over a phase counts DG_PHASE_W^2 times as much through its total as through
 * its segments (the totals are what a test reports). */
#define DG_PHASE_W 2.0
/* Segments of the fit space: a driving mode's samples, at least DG_SEG_MIN_N (shorter
 * stretches join the segment before) and at most DG_SEG_MAX_N (longer ones are cut). */
#define DG_SEG_MIN_N 3
#define DG_SEG_MAX_N 20
/* Below this measured speed the driver trace stays at rest, m/s (0.05 mph). */
#define DG_REST_MPS 0.0224
/* Learning iterations of the driver trace (dg_ilc_update). */
#define DG_ILC_ITER 3
/* Measured fuel below this is "no fuel" (fuel cut, engine off), kg/s. */
#define DG_CUT_KGPS 2e-5
/* A sample is stopped below this speed, m/s (0.5 mph). */
#define DG_STOP_MPS 0.2235
/* Acceleration and deceleration modes beyond this, m/s^2. */
#define DG_ACCEL_MPS2 0.15

/* An effect with its parameter values (SI), as inserted into a diagram. */
typedef struct dg_inst {
  const pr_effect *fx;
  char name[48];               /* block name in the diagram ("": the effect's name, made
                                  unique) */
  double v[PR_FX_MAXP];
  const char *text_param;      /* "basis=energy" or NULL */
  int wired;                   /* 1: its outputs drive the vehicle's ports; 0: a probe whose
                                  output is only watched (fuel effects) */
  char note[200];              /* added effects: the comment written above it */
} dg_inst;

/* One measured test. */
typedef struct dg_file {
  pr_meas m;
  const char *name;            /* file name without directory */
  int validation;              /* 1: --validate */
  int warm;                    /* first run starts warm */
  char *cycle[PR_MEAS_MAX_RUN];/* each run's driver trace as a cycle CSV (temporary): learnt
                                  so that the model drives the measured speed */
  char *plain[PR_MEAS_MAX_RUN];/* the measured speed itself (or the nominal cycle: nominal) as
                                  a cycle CSV (temporary) */
  double lag_s, win_s;         /* measurement chain: fuel read win_s averaged, lag_s late */
  double *u[PR_MEAS_MAX_RUN];  /* each run's driver trace at the knots tk (m/s) */
  double *tk[PR_MEAS_MAX_RUN]; /* its knots: the run's sample times from its start, s */
  double *ubest[PR_MEAS_MAX_RUN];
  double *vm[PR_MEAS_MAX_RUN]; /* the measured speed at the knots */
  double *unom[PR_MEAS_MAX_RUN];/* the recognised cycle's nominal speed at the knots (the
                                  measured speed outside it), NULL if none */
  double *u0[PR_MEAS_MAX_RUN]; /* where learning starts: vm, or unom when the model's driver
                                  on it drives the measured speed more closely */
  int nominal[PR_MEAS_MAX_RUN];/* 1: u0 is unom, and the run's plain trace (load probes,
                                  dg_job.plain) the nominal cycle, not the measured speed */
  double urms[PR_MEAS_MAX_RUN];/* speed error of ubest, m/s RMS */
  long nu[PR_MEAS_MAX_RUN];
  long *ai;                    /* analysis samples (indices into m), in phases, time order */
  long na;
  int *mode, *band, *phase;    /* per analysis sample */
  int *arun;                   /* run of each analysis sample */
  long off;                    /* its first element in the concatenated calibration vector */
  double *before, *after;      /* simulated fuel on every sample (g/s; NAN outside runs) */
  double *wb, *wa, *gb, *ga;   /* simulated engine speed (rad/s) and gear on every sample,
                                  before and after, when the test has those channels */
} dg_file;

/* A simulation of all runs of one test with one diagram text: the outputs on the measured
 * grid. */
typedef struct dg_job {
  const pr_diag *D;
  const char *text;            /* diagram */
  size_t len;
  int file, run;               /* the test (index in D->f) and its run */
  int nwatch;                  /* probe outputs watched */
  char watch[PR_MAX_WATCH][64];
  int keep;                    /* keep the raw run (for the chain estimate, pictures) */
  int plain;                   /* follow the trace the test's driver followed (the measured
                                  speed, or a nominal cycle: dg_file.nominal), not the learnt
                                  one */
  const char *cycle;           /* a trace of its own to follow (NULL: the file's) */
  /* results */
  double *sim;                 /* fuel on the run's samples i0..i1, g/s */
  double *probe[PR_MAX_WATCH]; /* fuel x probe output on the same grid, g/s */
  double *weng, *gear;         /* engine speed (rad/s) and gear on the grid, when the test has
                                  them */
  pr_run out;                  /* the raw run (kept with keep) */
  int rc;
  bd_err err;
} dg_job;

struct pr_diag {
  pr_diag_opts o;
  char vehicle_inst[64];       /* the root subsystem that offers the attach ports */
  int nf;
  dg_file f[2 * PR_DIAG_MAX_FILES];
  long N;                      /* analysis samples of the calibration tests */
  double *meas;                /* their measured fuel, g/s */
  long S;                      /* size of the fit space: Sseg segment totals, then one total
                                  per phase (weighted) */
  long Sseg;
  long *seg;                   /* segment of each analysis sample */
  long *pidx;                  /* fit-space entry of each analysis sample's phase total */
  double *pw;                  /* weight of each phase total (S entries, 1 for segments) */
  double *dtv;                 /* sample interval of each analysis sample, s */
  double *mseg;                /* measured fuel of each segment, g */
  double *tmpS;                /* scratch, S */
  int jobs;
  _Atomic long sims;           /* simulations run (calibrations count from threads) */
  int nadded;
  dg_inst added[PR_DIAG_MAX_ADDED];
  char tmpdir[4096];           /* holds the cycle files */
};

/* pr_diag_sim.c */
int dg_files_read(pr_diag *D, bd_err *e);
void dg_files_free(pr_diag *D);
typedef struct pr_edit pr_edit;
/* Insert one effect instance into an edited diagram (block, parameters, wires). */
int dg_insert(const pr_diag *D, pr_edit *ed, const dg_inst *in, bd_err *e);
/* The diagram text with insts (added effects and probes); malloc'd. */
char *dg_text(const pr_diag *D, const dg_inst *in, int n, size_t *len, bd_err *e);
/* Run jobs (in parallel, D->jobs at a time). -1 with e set from the first failed job. */
int dg_run(pr_diag *D, dg_job *jobs, int n, bd_err *e);
/* fn(ctx, i) for i in 0..n-1 on up to threads threads (this one among them), each i once. */
void dg_par_for(int n, int threads, void (*fn)(void *ctx, int i), void *ctx);
/* The same on at most threads threads (D->jobs when threads <= 0). */
int dg_run_n(pr_diag *D, dg_job *jobs, int n, int threads, bd_err *e);
void dg_job_free(dg_job *j);
/* Jobs for every run of the files selected (validation 0 or 1), with text and watches;
 * *n set. malloc'd array. */
dg_job *dg_jobs_for(pr_diag *D, int validation, const char *text, size_t len,
                    const char *const *watch, int nwatch, int keep, int plain, int *n);
/* Simulate the model with insts on every run of the calibration (validation 0) or validation
 * tests into each file's before (after 0) or after samples, first learning the driver traces
 * over iters iterations (from the current ones). first: the tests' first simulation: check
 * that the vehicle follows them and estimate the measurement chain. */
int dg_simulate(pr_diag *D, int validation, const dg_inst *insts, int ninsts, int after,
                int iters, int first, bd_err *e);
/* Choose each run's learning start u0 (dg_file): the measured speed, or the recognised cycle's
 * nominal trace when the model (diagram text) driving it reproduces the measured speed more
 * closely. */
int dg_choose_start(pr_diag *D, int validation, const char *text, size_t len, bd_err *e);
/* Learn V models' driver traces on the calibration tests side by side, each from where
 * learning starts, as dg_traces_reset then dg_simulate(..., 1, DG_ILC_ITER, 0) would one after
 * the other; out[v] (D->N) gets model v's fuel on the calibration vector (g/s). The files' own
 * traces and samples stay as they were. */
int dg_learn_many(pr_diag *D, const char *const *text, const size_t *len, int V, double **out,
                  bd_err *e);
/* Fuel on the measured grid of job j's run into dst (per sample of file, NAN outside runs). */
void dg_scatter(const pr_diag *D, const dg_job *j, const double *src, double *dst);
/* Estimate each selected file's measurement chain from kept jobs; then resample them. */
void dg_chain_estimate(pr_diag *D, dg_job *jobs, int n);
void dg_resample(const pr_diag *D, dg_job *j);
/* Iterative learning of each run's driver trace from kept jobs (the simulated speed against
 * the measured): records the best trace so far, then (update) changes the trace; *last_best:
 * every job's trace was the best so far. dg_ilc_finish takes the best traces and rewrites
 * the cycle files. */
int dg_ilc_update(pr_diag *D, const dg_job *jobs, int n, int update, int *last_best, bd_err *e);
int dg_ilc_finish(pr_diag *D, int validation, bd_err *e);
int dg_rewrite_cycles(pr_diag *D, int k, bd_err *e);
/* The model after is the model before (nothing added): copy the samples. */
void dg_after_is_before(pr_diag *D, int validation);
/* Back to the first driver traces (the measured speed), to learn them afresh for a model. */
int dg_traces_reset(pr_diag *D, int validation, bd_err *e);
/* The calibration tests' after samples and learnt traces (malloc'd), and back. */
double *dg_state_save(const pr_diag *D);
int dg_state_restore(pr_diag *D, const double *saved, bd_err *e);
/* Check that the vehicle followed each run's speed; -1 with e naming the file and row. */
int dg_check_follow(const pr_diag *D, const dg_job *jobs, int n, bd_err *e);

/* pr_diag_stat.c */
void dg_classify(pr_diag *D);
/* Split the calibration vector into segments of one driving mode (DG_SEG_MIN_N to
 * DG_SEG_MAX_N samples, inside one run): the space the effects are fitted in. */
int dg_segments(pr_diag *D, bd_err *e);
/* x on the calibration vector (g/s) summed over each segment (g). */
void dg_agg(const pr_diag *D, const double *x, double *out);
void dg_state(const pr_diag *D, int validation, int after, pr_diag_state *s);

/* pr_diag_fit.c */
int dg_loop(pr_diag *D, pr_diag_result *r, bd_err *e);

#endif
