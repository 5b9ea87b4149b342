/* pr_audit.h: the energy audit (the ALPHA paper's Figure 2) from the energy_audit block. */
#ifndef PR_AUDIT_H
#define PR_AUDIT_H

#include <stdio.h>

/* The energy_audit block's inputs, in its port order (doc/vehicle-model.md). */
typedef enum pr_audit_in {
  PR_AU_FUEL,
  PR_AU_BATTERY_STORED,
  PR_AU_BATTERY_LOSS,
  PR_AU_ENGINE,
  PR_AU_ROAD,
  PR_AU_GRADE,
  PR_AU_BRAKES,
  PR_AU_ACC_MECH,
  PR_AU_ACC_ELEC,
  PR_AU_STARTER,
  PR_AU_ALTERNATOR,
  PR_AU_LAUNCH,
  PR_AU_PUMP,
  PR_AU_SPIN,
  PR_AU_GEAR,
  PR_AU_FINAL_DRIVE,
  PR_AU_TIRE_SLIP,
  PR_AU_KE_VEHICLE,
  PR_AU_KE_ROTATING,
  PR_AU_PE,
  PR_AU_EFFECTS,       /* appended: energy taken by diagnosed effects (doc/effects.md) */
  PR_AU_N
} pr_audit_in;

/* Port names, index pr_audit_in. */
extern const char *const pr_audit_input_names[PR_AU_N];

/* One audit: the changes of the inputs over the audited interval(s), and the report lines
 * (J). The printed percentages are, as in Figure 2, shares of the total loss energy. */
typedef struct pr_audit {
  double d_J[PR_AU_N];       /* change of each input (end - start), summed over runs */
  unsigned connected;        /* bit i: input i is wired */
  int nruns;                 /* intervals summed */

  /* lines, filled by pr_audit_compute */
  double fuel_J, stored_J, kinetic_J, potential_J, total_consumed_J;
  double battery_loss_J;     /* shown at the top, part of battery_charge_J */
  double engine_J, usable_J, engine_efficiency_pct;
  double road_J, gradient_J, brakes_J;
  double starter_J, alternator_J, battery_charge_J, acc_elec_J, acc_mech_J, accessories_J;
  double launch_J, pump_J, spin_J, gear_J, gearbox_J, final_drive_J, tire_slip_J, driveline_J;
  double net_ke_J;
  double effects_J;          /* diagnosed effects; printed only when wired and nonzero */
  double total_loss_J, error_J, conservation_pct;
} pr_audit;

/* SAE J1711's tolerance on a test's battery net energy change, % of the fuel energy, within
 * which the test counts as charge-balanced (no correction). */
#define PR_NEC_TOL_PCT 1.0
/* The battery's net energy change (stored energy, + charged) as a % of the fuel energy. */
double pr_audit_nec_pct(const pr_audit *a);

/* Add the interval [a0 -> a1] (input values at its start and end) to a. */
void pr_audit_add(pr_audit *a, const double a0[PR_AU_N], const double a1[PR_AU_N],
                  unsigned connected);
/* The report lines from d_J. */
void pr_audit_compute(pr_audit *a);
/* Nonzero when the effects line is reported: its input is wired and took energy (a vehicle
 * whose effect ports keep their defaults books exactly 0 there, and its report is unchanged). */
int pr_audit_has_effects(const pr_audit *a);
/* Print the report (Figure 2's layout, kJ and %); title names the cycle. */
void pr_audit_print(FILE *f, const pr_audit *a, const char *title);

#endif
