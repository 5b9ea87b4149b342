/* dfco_window.c: effect: a fuel-cut enable speed and delay unlike the model's assumptions. */
#include "bd_block.h"
#include "effect.h"

enum { P_DW, P_DT };
enum { O_DW, O_DT };

static const bd_port_desc out[] = {
    {"dw", 1, 0, "rad/s", "offset of the fuel-cut enable speed (to vehicle.dfco_dw)"},
    {"dt", 1, 0, "s", "offset of the fuel-cut delay (to vehicle.dfco_dt)"},
};
static const bd_param_desc params[] = {
    {"dw", BD_REAL, "rad/s", "-200[rpm]", "enable speed offset, negative: fuel is cut down to "
     "lower engine speeds (assumption: doc/validation.md measures 194 s of fuel cut on the warm "
     "UDDS against 38 s simulated with the assumed 1000 rpm enable speed) (in rpm: range -600..1000)",
     NULL, -600 * BK_RPM, 1000 * BK_RPM},
    {"dt", BD_REAL, "s", "-1", "delay offset, negative: the cut starts sooner after the throttle "
     "closes (assumption, with dw: the model's 2 s delay is itself an assumption)", NULL, -5,
     10},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[O_DW][0] = bd_real(b, P_DW);
  b->y[O_DT][0] = bd_real(b, P_DT);
}

const bd_type bk_dfco_window = {
    .name = "dfco_window",
    .category = "effect",
    .summary = "fuel-cut enable speed and delay unlike the model's",
    .doc = "Effect for `alphasim diagnose`: the real engine cuts fuel on deceleration over "
           "another window than the model's assumed calibration (engine dfco_speed and "
           "dfco_delay). dw and dt, constant, are fed to vehicle.dfco_dw and vehicle.dfco_dt, "
           "which add them to the enable speed (with its exit speed) and to the delay. "
           "Signature: fuel in decelerations only - dw < 0 lets cuts start and last at lower "
           "engine speeds (more cut time in the low-speed decelerations of a UDDS), dt < 0 "
           "starts each cut sooner (less fuel at the start of every deceleration); nothing at "
           "idle, cruise or in accelerations, apart from the refuel after a cut. It is the "
           "effect to look for when the simulated fuel-cut time differs from the measured "
           "zero-fuel time.",
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .flags = BD_TYPE_CONST,
    .output = output,
};
