/* pr_synth.h: synthetic measured tests (`alphasim synth`): the model plus effects it does not
 * declare, through a 1 Hz fuel-meter chain (lag, averaging, noise, quantisation), written in
 * the Argonne D3 layout. */
#ifndef PR_SYNTH_H
#define PR_SYNTH_H

#include "pr_effect.h"
#include "pr_fuel.h"

#define PR_SYNTH_MAX_FX 4
#define PR_SYNTH_MAX_PARAM 16

typedef struct pr_synth_fx {
  const pr_effect *fx;
  int nparam;                          /* parameter settings: block parameter name and value
                                          text (an expression, units allowed: "120[s]") */
  const char *name[PR_SYNTH_MAX_PARAM];
  const char *value[PR_SYNTH_MAX_PARAM];
} pr_synth_fx;

typedef struct pr_synth_opts {
  const char *vehicle;
  const bd_type *const *registry;
  const char *const *set;
  int nset;
  const char *cycle;                   /* cycle CSV (time, speed) */
  int nfx;
  pr_synth_fx fx[PR_SYNTH_MAX_FX];
  int warm;                            /* start warm (soak 0) instead of cold */
  double lag_s;                        /* the meter reads this late */
  double window_s;                     /* and averages over this (0: instantaneous) */
  double dt_s;                         /* sample interval (1 s) */
  double noise_gps;                    /* Gaussian noise on nonzero readings, g/s (sd) */
  double noise_rel;                    /* and relative to the reading (sd) */
  double quantum_ccps;                 /* readings rounded to this (0.001 cc/s) */
  unsigned long seed;
  const pr_fuel *fuel;                 /* density of the volumetric reading */
  int channels;                        /* also write engine speed and gear (Eng_Spd[rpm], Gear) */
  const char *drift;                   /* an effect outside the library, for tests:
                                          "T0:T1:FRACTION" multiplies the readings from T0 to
                                          T1 by 1 + FRACTION x (t - T0)/(T1 - T0) */
  long max_steps;                      /* step budget of each simulation (0: BD_MAX_STEPS) */
} pr_synth_opts;

typedef struct pr_synth_result {
  double fuel_g, fuel_base_g;          /* over the cycle, with and without the effects */
  double effect_pct;                   /* 100 (fuel - base) / base */
  double meas_g;                       /* what the written readings integrate to */
  long rows;
} pr_synth_result;

/* Simulate and write the test to out (atomically; never over the vehicle or the cycle). */
int pr_synth_run(const pr_synth_opts *o, const char *out, pr_synth_result *r, bd_err *e);

#endif
