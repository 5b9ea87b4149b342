/* dfco_refuel.c: effect: extra fuel after a long deceleration fuel cut, decaying linearly. */
#include <math.h>

#include "bd_block.h"
#include "effect.h"

enum { P_GAIN, P_T_DECAY, P_T_MIN };
enum { I_DFCO };
/* discrete states: start of the current cut, start of the refuel enrichment (NaN: none) */
enum { D_CUT_T0, D_REFUEL_T0, NXD };

static const bd_port_desc in[] = {
    {"dfco", 1, 0, "1", "fuel-cut flag (the engine's dfco output; > 0.5: cut), read at major steps"},
};
static const bd_port_desc out[] = {
    {"fuel_adj", 1, 0, "1", "fractional fuel addition (to vehicle.fuel_adj): fuel x (1 + fuel_adj)"},
};
static const bd_param_desc params[] = {
    {"gain", BD_REAL, "1", "0.5", "fuel addition at the moment fuelling resumes (assumption; for "
     "scale, with t_decay 2 s it adds 0.12 % to the default Camry's UDDS, 7 cuts of 2 s or "
     "more, against the paper's +0.2..0.5 % for the whole refuel enrichment)", NULL, 0, 5},
    {"t_decay", BD_REAL, "s", "2", "time over which the addition falls linearly to 0 (paper, "
     "\"Engine Subsystem\": a few seconds)", NULL, 0.2, 20},
    {"t_min", BD_REAL, "s", "2", "shortest cut that is followed by the enrichment (assumption: the "
     "catalyst's oxygen storage refills after a few seconds of cut, paper \"Engine "
     "Subsystem\"); 0: every cut", NULL, 0, 20},
};

static void init(bd_block *b, bd_ctx *c) {
  (void)c;
  b->xd[D_CUT_T0] = b->xd[D_REFUEL_T0] = NAN;
}

static void output(bd_block *b, bd_ctx *c) {
  const double tr = b->xd[D_REFUEL_T0], td = bd_real(b, P_T_DECAY);
  double y = 0;
  if (!isnan(tr)) {
    const double r = bd_fmax(c->t - tr, 0.0);
    if (r < td) y = bd_real(b, P_GAIN) * (1 - r / td);
  }
  b->y[0][0] = y;
}

static void update(bd_block *b, bd_ctx *c) {
  const double t = c->t, eps = BK_EFFECT_TOL * c->h;
  double *xd = b->xd;
  if (b->u[I_DFCO][0] > 0.5) {
    if (isnan(xd[D_CUT_T0])) {
      xd[D_CUT_T0] = t;
      if (!isnan(xd[D_REFUEL_T0])) bd_changed(c);
      xd[D_REFUEL_T0] = NAN; /* a new cut ends any enrichment */
    }
    return;
  }
  if (!isnan(xd[D_CUT_T0])) { /* the cut ended at this step */
    if (t - xd[D_CUT_T0] >= bd_real(b, P_T_MIN) - eps) {
      xd[D_REFUEL_T0] = t;
      bd_changed(c);
    }
    xd[D_CUT_T0] = NAN;
  } else if (!isnan(xd[D_REFUEL_T0]) && t - xd[D_REFUEL_T0] >= bd_real(b, P_T_DECAY) - eps) {
    xd[D_REFUEL_T0] = NAN; /* decayed to 0: the output does not change */
  }
}

const bd_type bk_dfco_refuel = {
    .name = "dfco_refuel",
    .category = "effect",
    .summary = "extra fuel after a long deceleration fuel cut",
    .doc = "Effect for `alphasim diagnose`: the enrichment after deceleration fuel cut-off that "
           "refills the catalyst's oxygen storage (paper, \"Engine Subsystem\": after longer "
           "cuts, a multiplier on the base fuel decaying over a few seconds, +0.2..0.5 % on a "
           "cycle). The cut's length is counted from the first major step with dfco > 0.5 to "
           "the first without; when a cut of at least t_min ends at time t_r, fuel_adj = gain "
           "(1 - r/t_decay) for r = t - t_r < t_decay, else 0 (a new cut ends it early; shorter "
           "cuts add nothing). The flag is read at major steps, and the enrichment starts in "
           "the step where fuelling resumes; it decays continuously within steps. The output "
           "feeds vehicle.fuel_adj (fuel x (1 + fuel_adj)). Signature: a short fuel spike just "
           "after each long deceleration ends, at the tip-in or the return to idle, with an "
           "area of gain t_decay/2 times the fuel rate then; nothing after short cuts, in "
           "cruise or in accelerations away from a cut, so it grows with the number of long "
           "decelerations (UDDS stops) rather than with distance.",
    .in = in, .n_in = BD_COUNT(in),
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .nxd = NXD,
    .flags = BD_TYPE_TIME,
    .init = init,
    .output = output,
    .update = update,
};
