/* pr_meas.h: measured chassis-dynamometer tests: channels from a CSV with units in its header,
 * checked, split into runs (engine-off soaks) and phases (bags), spikes reported. */
#ifndef PR_MEAS_H
#define PR_MEAS_H

#include "bd_err.h"

#define PR_MEAS_MAX_RUN 16
#define PR_MEAS_MAX_PHASE 32
#define PR_MEAS_MAX_SPIKE 64

/* What to read and how. Zero-initialise; NULL column names mean "recognise" (the Argonne D3
 * names, then the generic ones: see pr_meas.c and doc/measured.md). */
typedef struct pr_meas_opts {
  const char *time_col;          /* --time COLUMN */
  const char *speed_col;         /* --speed COLUMN */
  const char *fuel_col;          /* --fuel-column COLUMN */
  const char *engine_speed_col;  /* optional channels: NULL recognises, "" or "-" never reads */
  const char *gear_col;
  const char *torque_col;
  const char *current_col;
  double density_kg_m3;          /* fuel density for a volumetric fuel column; <= 0: none
                                    given (a volumetric column is then an error) */
  const char *phases;            /* --phases "NAME:T0-T1,NAME:T0-T1,..." in file time (s), or
                                    NULL: runs and phases from the speed trace */
  double soak_min_s;             /* engine-off time that ends a run (0: PR_MEAS_SOAK_MIN_S) */
  double d3_density_kg_m3;       /* density used for the Argonne D3 fuel column
                                    (Eng_FuelFlow_Direct_DI, Tier 2 test fuel) when
                                    density_kg_m3 is not given; <= 0: none */
  const char *const *ref_cycles; /* NULL-terminated cycle CSV paths (time, speed) to recognise
                                    runs by (UDDS, HWFET, US06 from data/cycles); may be NULL */
} pr_meas_opts;

/* Engine-off time that separates two runs when neither --phases nor a shorter soak_min_s is
 * given (assumption: longer than any stop of the EPA cycles, 40 s in the UDDS, and shorter
 * than the 10-minute FTP soak). */
#define PR_MEAS_SOAK_MIN_S 120.0
/* Largest sample interval accepted (s); a longer one is a gap (an error naming its row). */
#define PR_MEAS_MAX_DT_S 5.0

/* A run: a stretch of driving the simulation runs as one piece (sample indices i0..i1). */
typedef struct pr_meas_run {
  long i0, i1;          /* first and last sample (inclusive) */
  double t0, t1;        /* their file times, s */
  double soak_s;        /* engine-off time before it (the first run of a file: -1, unknown) */
  char cycle[16];       /* recognised reference cycle ("udds", "hwfet", "us06") or "" */
  double cycle_rms_mps; /* RMS speed difference to that cycle, m/s (0 if none) */
  double cycle_shift_s; /* file time of the cycle's t = 0 (t0 unless the run starts early) */
  int cycle_ref;        /* index of that cycle in pr_meas_opts.ref_cycles, -1 if none */
} pr_meas_run;

/* A phase: a reported interval inside one run (a bag). */
typedef struct pr_meas_phase {
  char name[24];        /* "bag1".."bag4", "udds3_a" for UDDS runs, "hwfet", "us06", "run2" */
  int run;              /* index into run[] */
  double t0, t1;        /* file time, s */
} pr_meas_phase;

/* An isolated spike of the fuel channel: one sample far above both neighbours (kept in the
 * data, reported). */
typedef struct pr_meas_spike {
  long i;               /* sample index */
  int line;             /* file line */
  double t_s, fuel_kg_s;
} pr_meas_spike;

typedef struct pr_meas {
  char *path;
  long n;               /* samples */
  double *t;            /* s, file time, strictly increasing */
  double *v;            /* m/s, roll speed */
  double *fuel;         /* kg/s (converted with the density when volumetric) */
  double *w_eng;        /* rad/s, or NULL when the file has no engine speed */
  double *gear;         /* or NULL */
  double *T_eng;        /* N*m, or NULL */
  double *I_batt;       /* A, or NULL */
  int *line;            /* file line of each sample */
  char col_time[64], col_speed[64], col_fuel[64]; /* the headers used */
  int fuel_volumetric;  /* the fuel column was a volume flow */
  double density_kg_m3; /* the density used (0 if none) */
  double dt_s;          /* median sample interval */
  long nfuel_clipped;   /* fuel readings from -0.05 g/s to 0 (meter noise) read as 0 */
  int nrun;
  pr_meas_run run[PR_MEAS_MAX_RUN];
  int nphase;
  pr_meas_phase phase[PR_MEAS_MAX_PHASE];
  int nspike;           /* spikes stored in spike[] (at most PR_MEAS_MAX_SPIKE) */
  int nspike_total;     /* spikes found (more than nspike when spike[] is full) */
  pr_meas_spike spike[PR_MEAS_MAX_SPIKE];
} pr_meas;

/* Read and check a measured test (o may be NULL: all defaults). Errors, each "FILE:LINE:
 * message" naming the row (file line) and column where there is one, and -1, *m left empty:
 * missing file, no data rows, a ragged row, a column missing or not found (the message lists
 * the columns the file has), a non-numeric, empty, NaN or infinite cell, time not strictly
 * increasing (duplicate or backwards), a gap longer than PR_MEAS_MAX_DT_S, a column without a
 * unit or of the wrong dimension, negative fuel or speed, a volumetric fuel column without a
 * density, fewer than 10 samples, no run (engine off throughout) or more than PR_MEAS_MAX_RUN,
 * a reference cycle that cannot be read, a bad --phases text or a phase outside the data or
 * outside one run, more than PR_MEAS_MAX_PHASE phases. */
int pr_meas_read(const char *path, const pr_meas_opts *o, pr_meas *m, bd_err *e);
void pr_meas_free(pr_meas *m);

/* Trapezoid integrals over [t0, t1] (file time; samples inside, the ends interpolated; the
 * interval clipped to the data): fuel in kg and distance in m. */
double pr_meas_fuel_kg(const pr_meas *m, double t0_s, double t1_s);
double pr_meas_distance_m(const pr_meas *m, double t0_s, double t1_s);

#endif
