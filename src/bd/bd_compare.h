/* bd_compare.h: compare a result time series with a reference (per-signal tolerances). */
#ifndef BD_COMPARE_H
#define BD_COMPARE_H

#include <stdio.h>

#include "bd_csv.h"
#include "bd_err.h"

/* Rules (see doc/regression.md):
 * - Both files are CSV logs read with bd_csv_read; each needs a time column (bare name "time",
 *   seconds unless its header gives a unit) that is strictly increasing.
 * - Signals match by bare name (the header without its unit); values are compared in SI, so a
 *   result in m/s matches a reference in mph. Units of different dimensions fail the signal.
 * - The reference's time column is the grid: the result is linearly interpolated at every
 *   reference time (no extrapolation). Reference times outside the result's time range make
 *   the comparison fail (not an error): they are counted in noutside and reported once.
 * - A point passes when |result - ref| <= abstol + reltol * |ref|, with abstol in the unit of
 *   the reference column and |ref| its SI magnitude (the same thing for every unit except the
 *   affine temperatures degC/degF, whose relative part is taken of the kelvin value).
 * - A result value that is NaN or Inf fails the point; any non-numeric reference cell, and an
 *   empty or non-numeric result cell, is an error. */

#define BD_COMPARE_ABSTOL 1e-9  /* default absolute tolerance (reference column's unit) */
#define BD_COMPARE_RELTOL 1e-6  /* default relative tolerance */

/* ---- tolerances ---- */

/* One tolerance rule: signals whose bare name matches pattern get abstol / reltol. */
typedef struct bd_compare_rule {
  char *pattern;  /* glob on the bare signal name: '*' any run, '?' one character */
  double abstol;  /* absolute tolerance in the matched reference column's unit */
  double reltol;  /* relative tolerance (of |ref|) */
  char *file;     /* tolerance file the rule came from (NULL when added in code) */
  int line;       /* its line (0 when added in code) */
} bd_compare_rule;

/* Defaults plus rules; for a signal the last matching rule wins, else the defaults apply. */
typedef struct bd_compare_tol {
  double abstol;          /* default absolute tolerance (reference column's unit) */
  double reltol;          /* default relative tolerance */
  bd_compare_rule *rule;  /* in file order (later rules override earlier ones) */
  int nrule, caprule;
} bd_compare_tol;

/* A tolerance set with the given defaults and no rules; NULL when out of memory. */
bd_compare_tol *bd_compare_tol_new(double abstol, double reltol);
void bd_compare_tol_free(bd_compare_tol *t);

/* Append one rule (file may be NULL). -1 with e set for a negative or non-finite tolerance or
 * an empty pattern. */
int bd_compare_tol_add(bd_compare_tol *t, const char *pattern, double abstol, double reltol,
                       const char *file, int line, bd_err *e);

/* Append the rules of a tolerance file: one rule a line, "PATTERN ABSTOL RELTOL" separated by
 * blanks; '#' starts a comment; blank lines are skipped. A bad line is an error naming the file
 * and line (nothing is appended then). */
int bd_compare_tol_read(bd_compare_tol *t, const char *path, bd_err *e);

/* The rule that applies to a bare signal name (the last match), or NULL for the defaults. */
const bd_compare_rule *bd_compare_tol_find(const bd_compare_tol *t, const char *name);

/* Nonzero when name matches the glob pattern: fnmatch(3) without flags ('*', '?', '[...]'). */
int bd_compare_glob(const char *pattern, const char *name);

/* ---- results ---- */

typedef enum bd_compare_status {
  BD_COMPARE_PASS,     /* every compared point within tolerance */
  BD_COMPARE_FAIL,     /* at least one point outside tolerance (or a NaN/Inf result) */
  BD_COMPARE_MISSING,  /* in the reference but not in the result */
  BD_COMPARE_UNIT      /* the result column's unit has other dimensions */
} bd_compare_status;

/* The verdict for one reference signal. Values are in the reference column's unit, times in
 * the reference time column's unit. */
typedef struct bd_compare_signal {
  char *name;              /* bare name */
  char *unit;              /* reference column's unit as written ("" when the header has none) */
  char *result_unit;       /* result column's unit ("" when none or missing) */
  int ref_col, res_col;    /* column indices (res_col -1 when missing) */
  bd_compare_status status;
  double abstol, reltol;   /* tolerances applied */
  const bd_compare_rule *rule; /* the rule that set them (NULL: defaults); points into the tol */
  int npoints;             /* reference points compared (inside the result's time range) */
  int nfail;               /* points outside tolerance */
  /* The reported point: the largest |dev| among failing points, or over all points when none
   * fails (all zero when npoints is 0). */
  double t;                /* its time */
  double dev;              /* |result - ref| there (Inf when the result is NaN or Inf) */
  double ref, res;         /* reference and (interpolated) result values there */
  double tol;              /* allowed deviation there: abstol + reltol * |ref| */
  double max_dev;          /* largest |result - ref| over all points */
  double t_first_fail;     /* first time outside tolerance (when nfail > 0) */
} bd_compare_signal;

/* The whole comparison. */
typedef struct bd_compare {
  char *result_file, *reference_file;
  char *time_unit;          /* reference time column's unit ("s" when the header has none) */
  int npoints;              /* reference rows */
  double ref_t0, ref_t1;    /* reference time range */
  double res_t0, res_t1;    /* result time range (in the reference time unit) */
  int noutside;             /* reference points outside the result's time range */
  double t_outside;         /* the first of them */
  bd_compare_signal *sig;   /* compared reference signals, in reference column order */
  int nsig;
  char **extra;             /* headers of result signals that are not in the reference */
  int nextra;
  int nskipped;             /* reference signals left out by the signal patterns */
  int npass, nfail;         /* signals passed / failed */
  int pass;                 /* overall: every signal passed and the time range is covered */
} bd_compare;

/* Options; zero-initialise. */
typedef struct bd_compare_opts {
  const bd_compare_tol *tol;     /* NULL: BD_COMPARE_ABSTOL / BD_COMPARE_RELTOL for all */
  const char *const *signals;    /* compare only reference signals matching one of these globs */
  int nsignals;                  /* (0: all); a pattern matching nothing is an error */
} bd_compare_opts;

/* Compare two tables already read. NULL with e set on an error (no time column, time not
 * increasing, a bad cell, duplicate signal names, no signals to compare). The result refers
 * to o->tol's rules: keep the tolerances alive while using it. */
bd_compare *bd_compare_tables(const bd_csv *result, const bd_csv *reference,
                              const bd_compare_opts *o, bd_err *e);
/* Read both files and compare them. */
bd_compare *bd_compare_files(const char *result, const char *reference, const bd_compare_opts *o,
                             bd_err *e);
void bd_compare_free(bd_compare *c);

/* Nonzero when some compared signal matches the rule's pattern (to warn about unused rules). */
int bd_compare_rule_used(const bd_compare *c, const bd_compare_rule *r);

/* The human report: one line per signal ("PASS|FAIL name [unit]  worst |dev| D at t=T: ref=R
 * result=X tol=L"), a line for the time range when it is not covered, the signals not
 * compared, then "N signals: N passed, N failed". */
enum { BD_COMPARE_PRINT_FAILED = 1 }; /* flag: leave out passing signals */
void bd_compare_print(FILE *f, const bd_compare *c, int flags);

#endif
