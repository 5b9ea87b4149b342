/* fl_trans.c: transmission scaling, converter stall K-factor and torque ratio, driveline layout. */
#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "fl.h"

fl_kind fl_class_kind(const char *cls) {
  assert(cls);
  return strcasecmp(cls, "truck") == 0 ? FL_TRUCK : FL_CAR;
}

double fl_rated_torque(double engine_max_torque) {
  assert(engine_max_torque > 0);
  return FL_TRANS_RATED_FACTOR * engine_max_torque;
}

double fl_trans_scale(const fl_trans *base, double engine_max_torque, fl_trans *out) {
  assert(base && out);
  assert(base->rated_torque > 0 && engine_max_torque > 0);
  assert(base->npump >= 0 && base->npump <= FL_MAX_PTS);
  assert(base->ngear >= 0 && base->ngear <= FL_MAX_GEARS);
  double rated = fl_rated_torque(engine_max_torque);
  double f = rated / base->rated_torque;
  double fg = pow(f, FL_GEAR_INERTIA_EXP);
  if (out != base) *out = *base;
  out->rated_torque = rated;
  /* input torque loss, pump loss, line-pressure index, converter inertia: x f */
  out->spin0 *= f;
  out->spin1 *= f;
  for (int i = 0; i < out->npump; i++) out->pump_loss[i] *= f;
  out->line_pressure_index *= f;
  out->J_pump *= f;
  out->J_turbine *= f;
  /* gear-specific inertias: x f^1.5 */
  for (int i = 0; i < out->ngear; i++) out->J_gear[i] *= fg;
  return f;
}

void fl_loss_map_scale(double f, double *torque_bp, int nbp, double *loss, int nloss) {
  assert(f > 0);
  assert((nbp == 0 || torque_bp) && (nloss == 0 || loss));
  for (int i = 0; i < nbp; i++) torque_bp[i] *= f;
  for (int i = 0; i < nloss; i++) loss[i] *= f;
}

double fl_stall_speed_rpm(fl_kind kind) {
  return kind == FL_TRUCK ? FL_STALL_RPM_TRUCK : FL_STALL_RPM_CAR;
}

double fl_stall_torque_ratio(fl_kind kind) {
  return kind == FL_TRUCK ? FL_STALL_TR_TRUCK : FL_STALL_TR_CAR;
}

double fl_k_factor(fl_kind kind, double rated_torque) {
  assert(rated_torque > 0);
  return fl_stall_speed_rpm(kind) / sqrt(rated_torque);
}

const char *fl_driveline_layout(fl_drive vehicle, fl_drive trans_origin) {
  if (trans_origin != FL_FWD && trans_origin != FL_RWD) return NULL;
  int rear = vehicle != FL_FWD; /* RWD, and AWD taken as RWD (assumption) */
  if (trans_origin == FL_FWD) return rear ? "rwd_fwd_trans" : "fwd";
  return rear ? "rwd" : "fwd_rwd_trans";
}

int fl_drive_parse(const char *s, fl_drive *out) {
  assert(s && out);
  static const struct {
    const char *name;
    fl_drive d;
  } names[] = {{"F", FL_FWD}, {"fwd", FL_FWD}, {"R", FL_RWD}, {"rwd", FL_RWD},
               {"A", FL_AWD}, {"4", FL_AWD},   {"awd", FL_AWD}, {"4wd", FL_AWD}};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (strcasecmp(s, names[i].name) == 0) {
      *out = names[i].d;
      return 0;
    }
  return -1;
}
