/* pr_effect.h: the effect library of `alphasim diagnose` as data: each effect's block type, how
 * it is wired to the vehicle's attach ports, its calibrated parameters and probe variants. */
#ifndef PR_EFFECT_H
#define PR_EFFECT_H

#include "bd.h"

#define PR_FX_MAXP 6    /* parameters of an effect that diagnose sets */
#define PR_FX_MAXVAR 6  /* probe variants of an effect */
#define PR_FX_MAXIO 3   /* wired inputs / outputs of an effect block */

/* How an effect acts: on the fuel only (its block's output scales the engine's fuel rate and
 * changes nothing else, so its signature comes from one run with the block not wired), or on
 * the vehicle's dynamics, loads or controls (a run with the block wired). */
typedef enum pr_fx_kind { PR_FX_FUEL, PR_FX_LOAD } pr_fx_kind;

/* A parameter diagnose writes: SI inside; written to the diagram in `unit` (scale: SI per
 * unit). Its bounds are the block parameter's range (bd_param_desc min/max). */
typedef struct pr_fx_param {
  const char *name;   /* the block parameter */
  const char *unit;   /* unit written in the diagram and the report ("" dimensionless) */
  double scale;       /* SI value of one `unit` */
  double step;        /* SI: a meaningful change (finite differences, search steps) */
  double lo, hi;      /* SI: diagnose's calibration bounds when tighter than the block's range
                         (lo < hi; 0, 0: the block parameter's range) */
  int in_test;        /* 1: a decay time that must show within the tests: at most half the
                         longest first run diagnosed; 2: a decay energy (engine work): at
                         most half the work of that run (diagnose estimates it from its fuel) */
} pr_fx_param;

/* A probe: the parameter values of one shape (SI), the one the linear fit scales, and the
 * parameters the calibration then moves. */
typedef struct pr_fx_var {
  const char *label;           /* "tau 60 s" */
  double v[PR_FX_MAXP];        /* every parameter of the effect, SI */
  int amp;                     /* index of the parameter the signature is linear in (about) */
  unsigned cal;                /* bit p: calibrated */
  const char *text_param;      /* a fixed text parameter "name=value" (e.g. "basis=energy"), or NULL */
  /* Fuel effects: the output is a sum of terms, each an amplitude times a shape of one
   * parameter (cold_start: gain x f(tau) + gain_cat x g(tau_cat)); the calibration searches
   * the shapes on a grid and solves the amplitudes by least squares. */
  int shape;                   /* parameter of amp's term's shape, -1 if none */
  int amp2, shape2;            /* a second term (-1: none) */
} pr_fx_var;

typedef struct pr_effect {
  const char *name;            /* effect and block type name */
  pr_fx_kind kind;
  const char *mechanism;       /* one line for reports */
  int nin;                     /* block inputs fed from vehicle outports */
  struct { const char *port, *from; } in[PR_FX_MAXIO];
  int nout;                    /* block outputs into vehicle inports (the attach points) */
  struct { const char *port, *to; } out[PR_FX_MAXIO];
  int soak;                    /* the block's `soak` parameter follows the run's soak */
  int nparam;
  pr_fx_param param[PR_FX_MAXP];
  int nvar;
  pr_fx_var var[PR_FX_MAXVAR];
} pr_effect;

/* The library (doc/effects.md), in the order of the issue. */
extern const pr_effect pr_effects[];
extern const int pr_neffects;
/* An effect by name; NULL if unknown. */
const pr_effect *pr_effect_find(const char *name);
/* Bounds (SI) of parameter p of fx from its block type in reg; -1 with e set when the type or
 * parameter is missing or has no range. */
int pr_effect_bounds(const bd_type *const *reg, const pr_effect *fx, int p, double *lo,
                     double *hi, bd_err *e);

/* The root subsystem instance of the vehicle diagram at path (text: its XML in memory, or
 * NULL) that offers the attach ports (it has an inport fuel_adj), into buf; -1 with e set. */
int pr_effect_vehicle(const char *path, const char *text, size_t len, char *buf, size_t n,
                      bd_err *e);

typedef struct pr_edit pr_edit;
/* Insert effect fx as block `name` into an edited diagram whose vehicle instance is vehicle:
 * the block with the parameters names/values/units (NULL-terminated; value texts, units may
 * be NULL), its inputs from the vehicle's outports, and, when wired, its outputs into the
 * vehicle's attach ports (summed with what already drives them). */
int pr_effect_insert(pr_edit *ed, const char *vehicle, const pr_effect *fx, const char *name,
                     const char *const *names, const char *const *values,
                     const char *const *units, int wired, bd_err *e);

#endif
