/* pr_diag.h: the measured-data loop (`alphasim diagnose`): simulate a vehicle on measured
 * speed traces, find the fuel residual, attribute it to library effects, add and calibrate
 * them, and report the error before and after. */
#ifndef PR_DIAG_H
#define PR_DIAG_H

#include <stdio.h>

#include "pr_effect.h"
#include "pr_fuel.h"
#include "pr_meas.h"

#define PR_DIAG_MAX_FILES 16
#define PR_DIAG_MAX_ADDED 8
#define PR_DIAG_NMODE 4   /* idle, cruise, acceleration, deceleration */
#define PR_DIAG_NBAND 5   /* stopped, 0-20, 20-40, 40-60, 60+ mph */

typedef struct pr_diag_opts {
  const char *vehicle;             /* the vehicle diagram */
  const bd_type *const *registry;
  const char *const *set;          /* NAME=EXPR overrides of its root parameters */
  int nset;
  int nfiles;                      /* measured tests to calibrate on */
  const char *files[PR_DIAG_MAX_FILES];
  int nvalidate;                   /* tests to validate on (the updated model unchanged) */
  const char *validate[PR_DIAG_MAX_FILES];
  int nwarm;                       /* tests whose first run starts warm (--warm FILE) */
  const char *warm[PR_DIAG_MAX_FILES];
  pr_meas_opts meas;               /* columns, density, phases, reference cycles */
  int max_effects;                 /* most effects to add (0: PR_DIAG_MAX_ADDED) */
  const char *only;                /* comma-separated effect names to consider (NULL: all) */
  int jobs;                        /* simulations at once (0: the number of CPUs, at most 4) */
  int verbose;                     /* progress on stderr */
  long max_steps;                  /* step budget of each simulation (0: BD_MAX_STEPS) */
} pr_diag_opts;

/* Fuel error summary of a set of samples. */
typedef struct pr_diag_err {
  double meas_g, sim_g;            /* fuel (trapezoid over the samples) */
  double dist_mi;                  /* measured distance */
  double error_pct;                /* 100 (sim - meas) / meas */
  double rmse_gps;                 /* fuel-rate RMSE on the measured grid */
  double ss;                       /* sum of squares of the fuel-rate residual, (g/s)^2 */
  long n;                          /* samples */
} pr_diag_err;

/* Where the residual sits. */
typedef struct pr_diag_cell {
  double time_s, meas_g, sim_g, ss;
  long n;
} pr_diag_cell;

typedef struct pr_diag_phase {
  char file[64];                   /* file name (no directory) */
  char name[24];                   /* phase name */
  pr_diag_err err;
} pr_diag_phase;

/* The model against the tests at one point of the loop (before, after). */
typedef struct pr_diag_state {
  pr_diag_err total;               /* over every phase of the tests */
  int nphase;
  pr_diag_phase phase[PR_DIAG_MAX_FILES * PR_MEAS_MAX_PHASE];
  pr_diag_cell mode[PR_DIAG_NMODE], band[PR_DIAG_NBAND];
  double cut_meas_s, cut_sim_s;    /* fuel cut while moving */
  int has_ftp;                     /* bags 1-3 of one file: the FTP-75 composite */
  double w_rmse_rpm;               /* engine speed against the measured (NAN: no channel) */
  double gear_pct;                 /* samples in the measured gear while moving (NAN: none) */
  double ftp_meas_gpm, ftp_sim_gpm, ftp_error_pct;
} pr_diag_state;

/* An effect in the report: added (with its calibrated parameters) or rejected (with why). */
typedef struct pr_diag_effect {
  const pr_effect *fx;
  char variant[48];                /* the probe it started from */
  double v[PR_FX_MAXP];            /* parameters, SI */
  double lo[PR_FX_MAXP], hi[PR_FX_MAXP];
  unsigned cal;                    /* calibrated parameters */
  unsigned at_bound;               /* parameters that ended at a bound */
  double explained_pct;            /* share of the before-residual's sum of squares */
  double d_fuel_pct;               /* change of total fuel it made, % of measured */
  double dbic;                     /* information criterion change (negative: better) */
  char why[160];                   /* rejected: the reason */
} pr_diag_effect;

typedef struct pr_diag_result {
  int nfiles;
  char file[PR_DIAG_MAX_FILES][64];
  double lag_s[PR_DIAG_MAX_FILES], window_s[PR_DIAG_MAX_FILES]; /* measurement chain */
  int nspike;                      /* spikes in the calibration tests (kept) */
  char spikes[256];
  double noise_gps;                /* noise level estimated from the residual */
  pr_diag_state before, after;
  int nadded;
  pr_diag_effect added[PR_DIAG_MAX_ADDED];
  int nrejected;
  pr_diag_effect rejected[64];
  double unexplained_pct;          /* after-residual SS, % of the before-residual SS */
  int nval;                        /* validation */
  pr_diag_state val_before, val_after;
  long sims;                       /* simulations run */
  double wall_s;
} pr_diag_result;

typedef struct pr_diag pr_diag;

/* Read the tests, simulate, and run the loop. NULL with e set on bad input (file, row and
 * column), the result in r otherwise. */
pr_diag *pr_diag_run(const pr_diag_opts *o, pr_diag_result *r, bd_err *e);
void pr_diag_free(pr_diag *d);

/* The diagnosed diagram: the input's text with the added effects (a libxml2 edit keeping its
 * comments and layout), written atomically to path (never the input). */
int pr_diag_write(pr_diag *d, const char *path, bd_err *e);
/* Text report (tables) and JSON (doc/diagnose.md). */
void pr_diag_print(FILE *f, const pr_diag_opts *o, const pr_diag_result *r);
void pr_diag_json(FILE *f, const pr_diag_opts *o, const pr_diag_result *r, const char *diagram);
/* Pictures into dir: measured vs before vs after fuel rate, residual before and after,
 * cumulative fuel, one set per test. */
int pr_diag_plots(pr_diag *d, const char *dir, bd_err *e);

#endif
