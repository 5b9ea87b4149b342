/* tire_slip.c: effect: tire and roll slip above the model's force-slip curve. */
#include "bd_block.h"
#include "effect.h"

enum { P_GAIN };

static const bd_port_desc out[] = {
    {"gain", 1, 0, "1", "extra slip as a fraction of the force-slip curve's (to vehicle.slip_gain)"},
};
static const bd_param_desc params[] = {
    {"gain", BD_REAL, "1", "0.5", "extra tire and dyno-roll slip relative to the model's curve "
     "(assumption: the paper, \"Tires\", makes the curve's normalisation tunable for slip that "
     "differs from observations; 0.5: half as much slip again)", NULL, 0, 5},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = bd_real(b, P_GAIN);
}

const bd_type bk_tire_slip = {
    .name = "tire_slip",
    .category = "effect",
    .summary = "tire and roll slip above the model's force-slip curve",
    .doc = "Effect for `alphasim diagnose`: more slip between tire and road (or dyno roll) "
           "than the tire block's force-slip curve gives (paper, \"Tires\": the slip loss is "
           "F v slip and the curve's normalisation is tunable when simulated slip differs from "
           "tests). gain, constant, fed to vehicle.slip_gain, which raises the slip at every "
           "force by that fraction. Since the slip grows with the tractive force, the extra loss "
           "grows about as F^2 v. Signature: extra fuel in hard accelerations at speed (US06), "
           "little at steady cruise (small force) and none at idle or in decelerations with "
           "fuel cut; the wheels and hence the engine also turn slightly faster for a given "
           "road speed under load.",
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .flags = BD_TYPE_CONST,
    .output = output,
};
