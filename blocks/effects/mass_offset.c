/* mass_offset.c: effect: a test mass unlike the model's (extra or missing kilograms). */
#include "bd_block.h"
#include "effect.h"

enum { P_DM };

static const bd_port_desc out[] = {
    {"m", 1, 0, "kg", "mass added to the vehicle (to vehicle.m_extra)"},
};
static const bd_param_desc params[] = {
    {"dm", BD_REAL, "kg", "100", "mass difference, test minus model (assumption: one or two "
     "equivalent test weight classes, 125 lb (57 kg) apart for cars and 250 lb for heavier "
     "vehicles, 40 CFR 86.129 and 1066.805); negative: the model is heavier", NULL, -400, 800},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = bd_real(b, P_DM);
}

const bd_type bk_mass_offset = {
    .name = "mass_offset",
    .category = "effect",
    .summary = "a test mass unlike the model's",
    .doc = "Effect for `alphasim diagnose`: the vehicle was tested at another inertia than the "
           "model assumes (a different equivalent test weight class, 40 CFR 1066, or a wrong "
           "curb weight); m = dm, constant, fed to vehicle.m_extra, which adds it to the "
           "vehicle's mass. Signature: the extra force dm a while accelerating, so fuel rises "
           "in proportion to the acceleration and the speed it is reached at, most in "
           "aggressive driving (US06) and at every launch; part of it returns as longer "
           "coasts and fuel cuts in decelerations; nothing at idle and next to nothing at "
           "steady cruise (the road load comes from coastdown coefficients, which do not scale "
           "with the mass, except on a grade), which tells it from a road grade or a spin loss "
           "(forces present at cruise).",
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .flags = BD_TYPE_CONST,
    .output = output,
};
