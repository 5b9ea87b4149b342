/* spin_loss.c: effect: viscous driveline drag proportional to the transmission input speed. */
#include <math.h>

#include "bd_block.h"
#include "effect.h"

enum { P_T_REF, P_W_REF };
enum { I_W };

static const bd_port_desc in[] = {
    {"w", 1, BD_FT, "rad/s", "transmission input (turbine) speed, vehicle.w_turbine"},
};
static const bd_port_desc out[] = {
    {"T", 1, 0, "N*m", "extra drag torque at the transmission input (to vehicle.T_drag), "
     "T_ref w / w_ref"},
};
static const bd_param_desc params[] = {
    {"T_ref", BD_REAL, "N*m", "1", "extra drag at w_ref (assumption: the order of the model's own "
     "spin loss, 0.8 N*m at 1000 rpm in diagrams/vehicles/camry_2018.xml, itself an "
     "assumption); negative: the model's spin loss is too high", NULL, -5, 15},
    {"w_ref", BD_REAL, "rad/s", "1000[rpm]", "speed at which the drag is T_ref, > 0 (a scale, not "
     "calibrated)", NULL},
};

static int configure(bd_block *b, bd_err *e) {
  const double w = bd_real(b, P_W_REF);
  if (!(w > 0) || !isfinite(w)) return bd_param_err(b, P_W_REF, e, "must be > 0 (got %g)", w);
  return 0;
}

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = bd_real(b, P_T_REF) * b->u[I_W][0] / bd_real(b, P_W_REF);
}

const bd_type bk_spin_loss = {
    .name = "spin_loss",
    .category = "effect",
    .summary = "extra viscous driveline drag (open clutches, bearings, seals)",
    .doc = "Effect for `alphasim diagnose`: drag in the transmission the model's spin-loss map "
           "lacks (the paper, \"Vehicle Subsystem\", measures it in neutral on a test stand: "
           "open clutch packs, bearings, seals, churning), taken as viscous: T = T_ref w / "
           "w_ref at the transmission input speed w (vehicle.w_turbine), fed to vehicle.T_drag. "
           "Its power T_ref w^2 / w_ref grows with the square of the input speed. Signature: "
           "extra fuel wherever the transmission turns - at cruise and in accelerations, more "
           "at higher engine speed (low gears, highway), none at a stop (the turbine stands "
           "still) or at idle; it shortens coasts. Unlike a road grade its force is not the "
           "same at every speed, and unlike a mass offset it is there at steady cruise.",
    .in = in, .n_in = BD_COUNT(in),
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .configure = configure,
    .output = output,
};
