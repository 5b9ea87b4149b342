/* tc_slip.c: effect: controlled slip of the torque converter clutch while locked. */
#include "bd_block.h"
#include "effect.h"

enum { P_SLIP };

static const bd_port_desc out[] = {
    {"slip", 1, 0, "rad/s", "slip speed of the locked converter clutch (to vehicle.tc_slip)"},
};
static const bd_param_desc params[] = {
    {"slip", BD_REAL, "rad/s", "30[rpm]", "pump minus turbine speed while locked (assumption: "
     "slip-controlled lockup clutches hold a target slip of some tens of rpm, 20-50 rpm being "
     "the usual figure, no measured value checked; Toyota's US patent 5,683,329 controls to a "
     "target slip speed chosen for fuel economy; the paper models it only as a 98-100 % locked "
     "efficiency) (in rpm: range 0..200)", NULL, 0, 200 * BK_RPM},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = bd_real(b, P_SLIP);
}

const bd_type bk_tc_slip = {
    .name = "tc_slip",
    .category = "effect",
    .summary = "controlled slip of the locked torque converter clutch",
    .doc = "Effect for `alphasim diagnose`: a lockup clutch that is controlled to slip rather "
           "than fully locked, for damping (paper, \"Torque Converter Lockup\": ALPHA simulates "
           "it as lockup at 98-100 % efficiency). slip, constant, fed to vehicle.tc_slip: "
           "while locked the engine turns that much faster than the turbine, and the clutch "
           "dissipates the transmitted torque times slip. Signature: a loss in proportion to "
           "the torque through the converter while locked - at cruise and in accelerations in "
           "the lockup gears (3rd and up in the present vintage), with a slightly higher engine "
           "speed there; nothing "
           "at idle, at launch or in the unlocked low gears (the converter slips anyway), and "
           "little in decelerations (small torque).",
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .flags = BD_TYPE_CONST,
    .output = output,
};
