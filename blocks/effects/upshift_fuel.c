/* upshift_fuel.c: effect: spark-retard fuel penalty for a fixed time after each upshift. */
#include <math.h>

#include "bd_block.h"
#include "effect.h"

enum { P_GAIN, P_DURATION };
enum { I_GEAR };
/* discrete states: the last engaged gear (0: none yet); start of the penalty (NaN: none) */
enum { D_LAST, D_T0, NXD };

static const bd_port_desc in[] = {
    {"gear", 1, 0, "1", "engaged gear (the gearbox's gear output; 0 mid-shift), read at major steps"},
};
static const bd_port_desc out[] = {
    {"fuel_adj", 1, 0, "1", "fractional fuel addition (to vehicle.fuel_adj): fuel x (1 + fuel_adj)"},
};
static const bd_param_desc params[] = {
    {"gain", BD_REAL, "1", "0.3", "fuel addition during the penalty (assumption; for scale, with "
     "duration 1 s it adds 3.6 % to the default Camry's UDDS, 84 upshifts, above the paper's "
     "+0.2..1 % for upshift torque management, which the engine's T_red already models)", NULL, 0, 3},
    {"duration", BD_REAL, "s", "1", "length of the penalty after the new gear engages (assumption: "
     "spark retard for shift quality lasts about the inertia phase of a shift, paper \"Engine "
     "Subsystem\")", NULL, 0.1, 5},
};

static void init(bd_block *b, bd_ctx *c) {
  (void)c;
  b->xd[D_LAST] = 0;
  b->xd[D_T0] = NAN;
}

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = isnan(b->xd[D_T0]) ? 0.0 : bd_real(b, P_GAIN);
}

static void update(bd_block *b, bd_ctx *c) {
  const double g = round(b->u[I_GEAR][0]);
  double *xd = b->xd;
  /* the penalty is a mode: it ends at the first major step at least duration after it began */
  if (!isnan(xd[D_T0]) && c->t - xd[D_T0] >= bd_real(b, P_DURATION) - BK_EFFECT_TOL * c->h) {
    xd[D_T0] = NAN;
    bd_changed(c);
  }
  if (!(g > 0)) return; /* mid-shift or neutral: the last engaged gear stays */
  if (xd[D_LAST] > 0 && g > xd[D_LAST]) {
    xd[D_T0] = c->t;
    bd_changed(c);
  }
  xd[D_LAST] = g;
}

const bd_type bk_upshift_fuel = {
    .name = "upshift_fuel",
    .category = "effect",
    .summary = "fuel penalty after each upshift (spark retard for shift quality)",
    .doc = "Effect for `alphasim diagnose`: the fuel an SI engine burns while its spark is "
           "retarded to cut torque during an upshift's inertia phase (paper, \"Engine "
           "Subsystem\": +0.2..1 % on the cycles). ALPHA reads its fuel map at the unreduced "
           "torque; this effect adds what remains. When a gear higher than the last engaged one "
           "engages (gear 0 mid-shift is skipped: 2 -> 0 -> 3 is an upshift, 3 -> 0 -> 2 is not; "
           "the first gear of the run is not), fuel_adj = gain for duration s from that major "
           "step, else 0; another upshift restarts it. The gear is read at major steps, and the "
           "penalty is a mode held over whole steps: it starts in the step where the new gear "
           "engages and ends at the first major step at least duration later (a duration "
           "between steps rounds up). The output feeds "
           "vehicle.fuel_adj (fuel x (1 + fuel_adj)). Signature: short steps of extra fuel just "
           "after each upshift, i.e. in the accelerations out of each stop (1-2, 2-3, ... in "
           "quick succession) and at tip-ins that upshift; nothing at idle, cruise, in "
           "decelerations or at downshifts, so it scales with the number of upshifts (many on a "
           "UDDS, few on a HWFET) and, unlike transient fuelling, not with how fast the power "
           "rises.",
    .in = in, .n_in = BD_COUNT(in),
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .nxd = NXD,
    .flags = BD_TYPE_TIME,
    .init = init,
    .output = output,
    .update = update,
};
