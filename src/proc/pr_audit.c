/* pr_audit.c: the energy audit report: lines from the energy_audit block's inputs, printed in
 * the layout of the ALPHA paper's Figure 2. */
#include "pr_audit.h"

#include <assert.h>
#include <math.h>
#include <string.h>

const char *const pr_audit_input_names[PR_AU_N] = {
    "fuel",   "battery_stored", "battery_loss", "engine",   "road",        "grade",
    "brakes", "acc_mech",       "acc_elec",     "starter",  "alternator",  "launch",
    "pump",   "spin",           "gear",         "final_drive", "tire_slip", "ke_vehicle",
    "ke_rotating", "pe", "effects",
};

void pr_audit_add(pr_audit *a, const double a0[PR_AU_N], const double a1[PR_AU_N],
                  unsigned connected) {
  assert(a && a0 && a1);
  for (int i = 0; i < PR_AU_N; i++) a->d_J[i] += a1[i] - a0[i];
  a->connected |= connected;
  a->nruns++;
}

#define BIT(i) (1u << (i))

double pr_audit_nec_pct(const pr_audit *a) {
  const double fuel = a->d_J[PR_AU_FUEL];
  return fuel > 0 ? 100 * a->d_J[PR_AU_BATTERY_STORED] / fuel : 0;
}

void pr_audit_compute(pr_audit *a) {
  const double *d = a->d_J;
  /* Energy drawn from stores that supply propulsion: none in the conventional model of
   * doc/vehicle-model.md. The battery, the kinetic and the potential energy are booked where
   * Figure 2 books them for a conventional vehicle: the battery's intake among the
   * accessories, the kinetic energy change and the gradient among the losses, signed. */
  a->fuel_J = d[PR_AU_FUEL];
  a->stored_J = 0;
  a->kinetic_J = 0;
  a->potential_J = 0;
  a->total_consumed_J = a->fuel_J + a->stored_J + a->kinetic_J + a->potential_J;
  a->battery_loss_J = d[PR_AU_BATTERY_LOSS];

  a->engine_J = d[PR_AU_ENGINE];
  a->usable_J = a->engine_J + a->stored_J + a->kinetic_J + a->potential_J;
  a->engine_efficiency_pct = a->fuel_J != 0 ? 100 * a->engine_J / a->fuel_J : NAN;

  a->road_J = d[PR_AU_ROAD];
  /* the work against gravity; the potential-energy change when grade is not wired */
  a->gradient_J = (a->connected & BIT(PR_AU_GRADE)) ? d[PR_AU_GRADE] : d[PR_AU_PE];
  a->brakes_J = d[PR_AU_BRAKES];

  a->starter_J = d[PR_AU_STARTER];
  a->alternator_J = d[PR_AU_ALTERNATOR];
  /* energy taken in at the battery's terminals: stored + internal loss */
  a->battery_charge_J = d[PR_AU_BATTERY_STORED] + d[PR_AU_BATTERY_LOSS];
  a->acc_elec_J = d[PR_AU_ACC_ELEC];
  a->acc_mech_J = d[PR_AU_ACC_MECH];
  a->accessories_J =
      a->starter_J + a->alternator_J + a->battery_charge_J + a->acc_elec_J + a->acc_mech_J;

  a->launch_J = d[PR_AU_LAUNCH];
  a->pump_J = d[PR_AU_PUMP];
  a->spin_J = d[PR_AU_SPIN];
  a->gear_J = d[PR_AU_GEAR];
  a->gearbox_J = a->pump_J + a->spin_J + a->gear_J;
  a->final_drive_J = d[PR_AU_FINAL_DRIVE];
  a->tire_slip_J = d[PR_AU_TIRE_SLIP];
  a->driveline_J = a->launch_J + a->gearbox_J + a->final_drive_J + a->tire_slip_J;

  a->net_ke_J = d[PR_AU_KE_VEHICLE] + d[PR_AU_KE_ROTATING];
  a->effects_J = d[PR_AU_EFFECTS];
  a->total_loss_J = a->road_J + a->gradient_J + a->brakes_J + a->accessories_J +
                    a->driveline_J + a->net_ke_J + a->effects_J;
  a->error_J = a->usable_J - a->total_loss_J;
  a->conservation_pct = a->usable_J != 0 ? 100 * a->total_loss_J / a->usable_J : NAN;
}

int pr_audit_has_effects(const pr_audit *a) {
  return (a->connected & BIT(PR_AU_EFFECTS)) && a->d_J[PR_AU_EFFECTS] != 0;
}

/* One line: label, value in kJ, optionally a share of base in %, and a mark when none of
 * the inputs behind it is wired. */
static void line(FILE *f, int indent, const char *label, double J, double base, int pct,
                 unsigned need, unsigned connected) {
  char lab[64];
  snprintf(lab, sizeof lab, "%*s%s", indent * 3, "", label);
  fprintf(f, "%-40s = %13.2f kJ", lab, J / 1000);
  if (pct) {
    if (base != 0)
      fprintf(f, "  %8.2f %%", 100 * J / base);
    else
      fprintf(f, "  %8s %%", "n/a");
  }
  if (need && !(need & connected)) fprintf(f, "   (not wired)");
  fputc('\n', f);
}

void pr_audit_print(FILE *f, const pr_audit *a, const char *title) {
  const unsigned c = a->connected;
  /* Figure 2's percentages: the top section's of the total energy consumed (battery losses
   * 308.29 kJ = 0.21 %), the losses' of the total loss energy (road load 31858.90 kJ of
   * 47757.20 kJ = 66.71 %; of the engine's 47750.53 kJ it would be 66.72 %) */
  const double T = a->total_consumed_J, B = a->total_loss_J;
  fprintf(f, "---- Energy Audit Report: %s ----\n", title);
  line(f, 0, "Total Energy Consumed", T, 0, 0, 0, c);
  line(f, 1, "Fuel Energy", a->fuel_J, 0, 0, BIT(PR_AU_FUEL), c);
  line(f, 1, "Stored Energy", a->stored_J, 0, 0, 0, c);
  line(f, 1, "Battery Internal Losses", a->battery_loss_J, T, 1, BIT(PR_AU_BATTERY_LOSS), c);
  line(f, 1, "Kinetic Energy", a->kinetic_J, 0, 0, 0, c);
  line(f, 1, "Potential Energy", a->potential_J, 0, 0, 0, c);
  line(f, 0, "Usable System Energy Provided", B, 0, 0, 0, c);
  line(f, 1, "Engine Energy", a->engine_J, 0, 0, BIT(PR_AU_ENGINE), c);
  {
    char lab[64];
    snprintf(lab, sizeof lab, "%*s%s", 3, "", "Engine Efficiency");
    if (isfinite(a->engine_efficiency_pct))
      fprintf(f, "%-40s = %13.2f %%\n", lab, a->engine_efficiency_pct);
    else
      fprintf(f, "%-40s = %13s %%\n", lab, "n/a");
  }
  line(f, 1, "Stored Energy", a->stored_J, 0, 0, 0, c);
  line(f, 1, "Kinetic Energy", a->kinetic_J, 0, 0, 0, c);
  line(f, 1, "Potential Energy", a->potential_J, 0, 0, 0, c);
  line(f, 0, "Energy Consumed by roadload", a->road_J, B, 1, BIT(PR_AU_ROAD), c);
  line(f, 0, "Energy Consumed by gradient", a->gradient_J, B, 1,
       BIT(PR_AU_GRADE) | BIT(PR_AU_PE), c);
  line(f, 0, "Energy Consumed by brakes", a->brakes_J, B, 1, BIT(PR_AU_BRAKES), c);
  line(f, 0, "Energy Consumed by Accessories", a->accessories_J, B, 1,
       BIT(PR_AU_STARTER) | BIT(PR_AU_ALTERNATOR) | BIT(PR_AU_BATTERY_STORED) |
           BIT(PR_AU_BATTERY_LOSS) | BIT(PR_AU_ACC_ELEC) | BIT(PR_AU_ACC_MECH), c);
  line(f, 1, "Starter", a->starter_J, B, 1, BIT(PR_AU_STARTER), c);
  line(f, 1, "Alternator", a->alternator_J, B, 1, BIT(PR_AU_ALTERNATOR), c);
  line(f, 1, "Battery Stored Charge", a->battery_charge_J, B, 1,
       BIT(PR_AU_BATTERY_STORED) | BIT(PR_AU_BATTERY_LOSS), c);
  line(f, 1, "Total Electrical Accessories", a->acc_elec_J, B, 1, BIT(PR_AU_ACC_ELEC), c);
  line(f, 1, "Total Mechanical Accessories", a->acc_mech_J, B, 1, BIT(PR_AU_ACC_MECH), c);
  line(f, 0, "Energy Consumed by Driveline", a->driveline_J, B, 1,
       BIT(PR_AU_LAUNCH) | BIT(PR_AU_PUMP) | BIT(PR_AU_SPIN) | BIT(PR_AU_GEAR) |
           BIT(PR_AU_FINAL_DRIVE) | BIT(PR_AU_TIRE_SLIP), c);
  line(f, 1, "Launch Device", a->launch_J, B, 1, BIT(PR_AU_LAUNCH), c);
  line(f, 1, "Gearbox", a->gearbox_J, B, 1, BIT(PR_AU_PUMP) | BIT(PR_AU_SPIN) | BIT(PR_AU_GEAR),
       c);
  line(f, 2, "Pump Loss", a->pump_J, B, 1, BIT(PR_AU_PUMP), c);
  line(f, 2, "Spin Loss", a->spin_J, B, 1, BIT(PR_AU_SPIN), c);
  line(f, 2, "Gear/Inertia Loss", a->gear_J, B, 1, BIT(PR_AU_GEAR), c);
  line(f, 1, "Final Drive", a->final_drive_J, B, 1, BIT(PR_AU_FINAL_DRIVE), c);
  line(f, 1, "Tire Slip", a->tire_slip_J, B, 1, BIT(PR_AU_TIRE_SLIP), c);
  if (pr_audit_has_effects(a))
    line(f, 0, "Effects (diagnosed)", a->effects_J, B, 1, BIT(PR_AU_EFFECTS), c);
  line(f, 0, "Net System Kinetic Energy Change", a->net_ke_J, B, 1,
       BIT(PR_AU_KE_VEHICLE) | BIT(PR_AU_KE_ROTATING), c);
  fputc('\n', f);
  line(f, 0, "Total Loss Energy", a->total_loss_J, 0, 0, 0, c);
  line(f, 0, "Simulation Error", a->error_J, 0, 0, 0, c);
  if (isfinite(a->conservation_pct))
    fprintf(f, "%-40s = %13.3f %%\n", "Energy Conservation", a->conservation_pct);
  else
    fprintf(f, "%-40s = %13s %%\n", "Energy Conservation", "n/a");
}
