/* shift_speed.c: effect: shift points at other engine speeds than the model's calibration. */
#include "bd_block.h"
#include "effect.h"

enum { P_DW };

static const bd_port_desc out[] = {
    {"dw", 1, 0, "rad/s", "engine speed offset of the shift points (to vehicle.shift_dw)"},
};
static const bd_param_desc params[] = {
    {"dw", BD_REAL, "rad/s", "100[rpm]", "shift speed offset, positive: gears held to higher "
     "engine speed (assumption: ALPHAshift's generic limits put the Camry's cruise in 6th at "
     "1,200-1,310 rpm where 7th or 8th would give 900-1,100 rpm, doc/validation.md; 100 rpm is "
     "a typical calibration difference) (in rpm: range -600..1000)", NULL, -600 * BK_RPM,
     1000 * BK_RPM},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = bd_real(b, P_DW);
}

const bd_type bk_shift_speed = {
    .name = "shift_speed",
    .category = "effect",
    .summary = "shift points at other engine speeds",
    .doc = "Effect for `alphasim diagnose`: the real transmission shifts at other engine speeds "
           "than the model's shift calibration (ALPHAshift's generic rules, or a shift table "
           "from another vehicle). dw, constant, fed to vehicle.shift_dw, which moves the "
           "engine speeds of the shift points: dw > 0 holds each gear longer (upshifts later, "
           "downshifts earlier), dw < 0 upshifts sooner. Signature: a change in the gear, and "
           "so in engine speed and friction, at a given road speed - fuel moves at low and "
           "middle speeds in accelerations and cruise where the gear choice differs (30-40 mph "
           "on a UDDS), little at highway speed in top gear and nothing at idle; it also "
           "changes how many decelerations start above the fuel-cut speed. It is the effect "
           "to look for when the residual follows the gear rather than the power.",
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .flags = BD_TYPE_CONST,
    .output = output,
};
