/* neutral_idle.c: effect: the torque converter partly decoupled while stopped on the brake. */
#include <math.h>

#include "bd_block.h"
#include "effect.h"

enum { P_FRACTION, P_DELAY, P_V_MAX };
enum { I_V, I_BRAKE };
/* discrete states: start of the stop condition (NaN: not met); decoupled (0/1) */
enum { D_T0, D_OPEN, NXD };

static const bd_port_desc in[] = {
    {"v", 1, 0, "m/s", "vehicle speed, read at major steps"},
    {"brake", 1, 0, "1", "brake pedal (the driver's brake output; > 0: pressed), read at major steps"},
};
static const bd_port_desc out[] = {
    {"open", 1, 0, "1", "share of the converter's drag removed (to vehicle.tc_open): fraction "
     "while decoupled, else 0"},
};
static const bd_param_desc params[] = {
    {"fraction", BD_REAL, "1", "0.8", "share of the converter's stall drag removed while "
     "decoupled (assumption: doc/validation.md finds the measured Camry's idle load about 7 N*m "
     "where the model has 11 N*m of converter drag plus 6 of alternator, i.e. about 90 % of "
     "the drag gone; rounded down)",
     NULL, 0, 1},
    {"delay", BD_REAL, "s", "1", "how long the vehicle must stand on the brake before the "
     "transmission decouples (assumption: a short delay against creep-stop-creep hunting)",
     NULL, 0, 10},
    {"v_max", BD_REAL, "m/s", "0.1", "speed below which the vehicle counts as stopped "
     "(assumption: 0.1 m/s, 0.22 mph)", NULL, 0.01, 2},
};

static void init(bd_block *b, bd_ctx *c) {
  (void)c;
  b->xd[D_T0] = NAN;
  b->xd[D_OPEN] = 0;
}

static void output(bd_block *b, bd_ctx *c) {
  (void)c;
  b->y[0][0] = b->xd[D_OPEN] != 0 ? bd_real(b, P_FRACTION) : 0.0;
}

static void update(bd_block *b, bd_ctx *c) {
  double *xd = b->xd;
  const int cond = b->u[I_V][0] < bd_real(b, P_V_MAX) && b->u[I_BRAKE][0] > 0;
  if (!cond) {
    xd[D_T0] = NAN;
    if (xd[D_OPEN] != 0) {
      xd[D_OPEN] = 0;
      bd_changed(c);
    }
    return;
  }
  if (isnan(xd[D_T0])) xd[D_T0] = c->t;
  if (xd[D_OPEN] == 0 && c->t - xd[D_T0] >= bd_real(b, P_DELAY) - BK_EFFECT_TOL * c->h) {
    xd[D_OPEN] = 1;
    bd_changed(c);
  }
}

const bd_type bk_neutral_idle = {
    .name = "neutral_idle",
    .category = "effect",
    .summary = "neutral idle control (converter decoupled at stops)",
    .doc = "Effect for `alphasim diagnose`: neutral idle control, which some automatics use to "
           "cut the converter's drag at a stop in drive by partly releasing a launch clutch. "
           "open = fraction once v < v_max and brake > 0 have held for delay s, and 0 as soon "
           "as either ends (the driver lifts off the brake or the car moves); both are read at "
           "major steps, so a change decided at one step applies from that step on. The output "
           "feeds vehicle.tc_open, the share of the converter's drag removed. Signature: lower "
           "fuel at idle in drive during stops only, starting delay s after the car stops and "
           "ending at the launch - the stops of a UDDS, any idle with the brake released "
           "excepted, nothing while moving; unlike a negative accessory load it "
           "changes fuel only in stops on the brake, by about the same amount in each "
           "(doc/validation.md: the measured Camry idles in drive at 0.140 g/s against the "
           "model's 0.175).",
    .in = in, .n_in = BD_COUNT(in),
    .out = out, .n_out = BD_COUNT(out),
    .params = params, .n_params = BD_COUNT(params),
    .nxd = NXD,
    .flags = BD_TYPE_TIME,
    .init = init,
    .output = output,
    .update = update,
};
