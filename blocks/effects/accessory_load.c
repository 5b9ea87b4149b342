/* accessory_load.c: effect: a constant extra accessory power on the crankshaft while running. */
#include "bd_block.h"
#include "effect.h"

enum { P_P, P_W_MIN };
enum { I_W, I_RUN };

static const bd_port_desc in[] = {
    {"w", 1, BD_FT, "rad/s", "engine speed"},
    {"running", 1, BD_FT | BD_OPTIONAL, "1",
     "1 while the engine fires (the engine's running output); 1 when unconnected"},
};
static const bd_port_desc out[] = {
    {"T", 1, 0, "N*m", "extra load torque on the crankshaft (to vehicle.T_load), P / max(w, w_min)"},
};
static const bd_param_desc params[] = {
    {"P", BD_REAL, "W", "200", "extra accessory power: belt-driven or electrical loads the model "
     "lacks (assumption: a cooling fan or the HVAC blower, a few hundred watts); negative: the "
     "model's accessory load is too high", NULL, -400, 3000},
    {"w_min", BD_REAL, "rad/s", "300[rpm]", "speed below which the torque stays at P / w_min, so "
     "it remains finite while cranking (assumption: below cranking speed, 200-300 rpm) (in rpm: "
     "range 95..1910)", NULL, 10, 200},
};

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  const int run = !bd_connected(b, I_RUN) || b->u[I_RUN][0] > 0.5;
  b->y[0][0] = run ? bd_real(b, P_P) / bd_fmax(b->u[I_W][0], bd_real(b, P_W_MIN)) : 0.0;
}

const bd_type bk_accessory_load = {
    .name = "accessory_load",
    .category = "effect",
    .summary = "extra accessory power on the engine while it runs",
    .doc = "Effect for `alphasim diagnose`: an accessory load the model lacks or overstates "
           "(fan, power steering, HVAC, alternator load; paper, \"Accessory Loads\"), taken off "
           "the crankshaft as a constant power: T = P / max(w, w_min) while running, 0 when the "
           "engine is off (a stopped engine drives no accessories). The output feeds "
           "vehicle.T_load, added to the engine's load torque. Signature: a nearly constant "
           "addition of fuel rate, about P divided by the engine's marginal efficiency, "
           "wherever the engine runs and is fuelled - the largest share at idle and light load "
           "(idle fuel rises with P > 0, falls with P < 0), a small share at high power; "
           "nothing during fuel cut-off (the load then only slows the coast) or engine-off, so "
           "it grows with running time rather than with distance or acceleration, and does "
           "not decay as a cold start does.",
    .in = in, .n_in = BD_COUNT(in),
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .output = output,
};
