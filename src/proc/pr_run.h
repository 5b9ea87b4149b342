/* pr_run.h: run a vehicle diagram over the test cycles and collect the results. */
#ifndef PR_RUN_H
#define PR_RUN_H

#include "bd.h"
#include "pr_test.h"

/* The vehicle: a diagram with a root parameter `cycle` (the drive cycle's CSV file, read by
 * its timeseries block through ref="cycle"), one test_meter block and optionally one
 * energy_audit block (doc/procedures.md, "Vehicle diagram conventions"). */
typedef struct pr_vehicle {
  const char *path;
  const bd_type *const *registry;
  const char *const *set;  /* the user's NAME=EXPR overrides of root parameters */
  int nset;
  const char *step;        /* solver step override (seconds, text), or NULL: the diagram's */
  const char *text;        /* the diagram's XML in memory (NULL: read path), as bd_opts.text */
  size_t text_len;
  long max_steps;          /* step budget of each run, as bd_opts.max_steps (0: default) */
  long long max_log_bytes; /* size budget of each series CSV, as bd_opts.max_log_bytes */
  const char *const *log;  /* extra signals logged into the series, as bd_opts.log */
  int nlog;
} pr_vehicle;

/* Most extra signals one model records besides the test meter's (pr_model_watch). */
#define PR_MAX_WATCH 32

/* ---- one loaded model ----------------------------------------------------------------------- */

typedef struct pr_model pr_model;

/* One simulation run's records. */
typedef struct pr_run {
  pr_trace tr;                        /* the test meter's inputs at every major step */
  int has_audit;
  unsigned audit_connected;           /* bit i: energy_audit input i is wired */
  double audit0[PR_AU_N], audit1[PR_AU_N]; /* audit inputs at the window's start and end */
  int nwatch;                         /* watched signals (pr_model_watch), in order */
  double *watch[PR_MAX_WATCH];        /* their values at every major step (tr.n each) */
} pr_run;

/* Check the vehicle diagram's conventions, then load it with cycle=cycle_csv, running from
 * PR_T_START_S to stop_s. NULL with e set. */
pr_model *pr_model_load(const pr_vehicle *v, const char *cycle_csv, double stop_s, bd_err *e);
void pr_model_free(pr_model *pm);
int pr_model_has_audit(const pr_model *pm);
/* The package vintage the vehicle declares (its test_meter's vintage parameter). */
pr_vintage pr_model_vintage(const pr_model *pm);
/* Logged signals of the vehicle diagram (what a series CSV would hold). */
int pr_model_nlog(const pr_model *pm);
/* Also record signal `name` (a block output or subsystem outport, as bd_model_signal; first
 * element) at every major step of the runs that follow, into pr_run.watch[index]. Returns the
 * index, or -1 with e set (unknown signal, too many). */
int pr_model_watch(pr_model *pm, const char *name, bd_err *e);
/* Run once, from the diagram's initial state, until until_s (or the model's stop time);
 * record the meter's inputs, and the audit inputs at audit_t0_s and audit_t1_s. series_csv:
 * where to write the diagram's log (NULL: nowhere). r is reset first. */
int pr_model_run(pr_model *pm, double until_s, double audit_t0_s, double audit_t1_s,
                 const char *series_csv, pr_run *r, bd_err *e);
void pr_run_free(pr_run *r);

/* ---- whole tests ---------------------------------------------------------------------------- */

typedef struct pr_opts {
  const char *data_dir;       /* holds cycles/ (the cycle CSVs) */
  const pr_fuel *fuel;
  int vintage;                /* pr_vintage of the cold-start adjustment; -1: the vehicle's
                                 (its test_meter's vintage parameter) */
  const char *series_dir;     /* NULL: no time series */
  const char *series_suffix;  /* appended to each series file name ("" for none) */
  const pr_test_def *cycle_def; /* PR_CYCLE: its definition (pr_cycle_def) */
  const char *cycle_path;     /* ... and its trace, as given (not under data_dir) */
} pr_opts;

/* The definition of test id in a run with options o (PR_CYCLE: o's). */
const pr_test_def *pr_test_def_of(const pr_opts *o, pr_test_id id);

/* Series file of run `run` of test id: DIR/<run name>.csv<suffix> (malloc'd). */
char *pr_series_path(const pr_opts *o, pr_test_id id, int run);

/* The engine-off time before run `run` of test id, s, for vehicles with a root parameter
 * `soak` (the cold_start effect): FTP 12 h then 10 min, other tests 0 (warm). */
double pr_run_soak_s(pr_test_id id, int run);
/* Nonzero when the model has a block of type `type`. */
int pr_model_has_type(const pr_model *pm, const char *type);

/* Run test id (all its runs) and compute its results into r. A vehicle that has a root
 * parameter `soak` gets each run's soak (pr_run_soak_s); with a cold_start block too, it
 * simulates its cold start and the FTP takes no Table 6 adjustment (r->cold_simulated). */
int pr_run_test(const pr_vehicle *v, pr_test_id id, const pr_opts *o, pr_test_result *r,
                bd_err *e);
/* The combined result, when FTP and HWFET are both in res. */
void pr_results_combine(pr_results *res);

#endif
