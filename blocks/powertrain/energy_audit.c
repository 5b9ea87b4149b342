/* energy_audit.c: sink that exposes a vehicle's cumulative energy flows to the audit report. */
#include "bd_block.h"

/* One optional input per audit line (doc/vehicle-model.md, "Energy audit lines"); the report
 * (src/proc/pr_audit.c) finds the ports by name. */
static const bd_port_desc in[] = {
    {"fuel", 1, BD_OPTIONAL, "J", "fuel energy (fuel mass x heating value)"},
    {"battery_stored", 1, BD_OPTIONAL, "J", "energy stored in the battery (+ charging)"},
    {"battery_loss", 1, BD_OPTIONAL, "J", "battery internal losses"},
    {"engine", 1, BD_OPTIONAL, "J", "engine brake work"},
    {"road", 1, BD_OPTIONAL, "J", "road load (ABC coefficients or drag + rolling resistance)"},
    {"grade", 1, BD_OPTIONAL, "J", "work against gravity on grades (signed)"},
    {"brakes", 1, BD_OPTIONAL, "J", "friction brakes"},
    {"acc_mech", 1, BD_OPTIONAL, "J", "mechanical accessory loads"},
    {"acc_elec", 1, BD_OPTIONAL, "J", "electrical accessory loads"},
    {"starter", 1, BD_OPTIONAL, "J", "starter losses"},
    {"alternator", 1, BD_OPTIONAL, "J", "alternator losses"},
    {"launch", 1, BD_OPTIONAL, "J", "launch device: converter fluid + lockup slip + launch clutch"},
    {"pump", 1, BD_OPTIONAL, "J", "transmission pump loss"},
    {"spin", 1, BD_OPTIONAL, "J", "gearbox spin loss"},
    {"gear", 1, BD_OPTIONAL, "J", "gear mesh + shift slip + gear inertia losses"},
    {"final_drive", 1, BD_OPTIONAL, "J", "final drive losses"},
    {"tire_slip", 1, BD_OPTIONAL, "J", "tire slip losses"},
    {"ke_vehicle", 1, BD_OPTIONAL, "J", "kinetic energy of the vehicle's translation"},
    {"ke_rotating", 1, BD_OPTIONAL, "J", "kinetic energy of the rotating inertias"},
    {"pe", 1, BD_OPTIONAL, "J", "potential energy (used for the gradient line when grade is "
                                "not connected)"},
    {"effects", 1, BD_OPTIONAL, "J", "energy taken by diagnosed effects that no other line holds "
                                     "(extra crank load work, extra road force work; "
                                     "doc/effects.md)"},
};

const bd_type bk_energy_audit = {
    .name = "energy_audit",
    .category = "sink",
    .summary = "the energy flows of a vehicle for the energy audit report",
    .doc = "A sink with no outputs: `alphasim test` finds the one energy_audit block of a "
           "vehicle diagram, reads its inputs at the start and at the end of every test cycle "
           "and prints their changes in the layout of the ALPHA paper's Figure 2 (fuel, "
           "stored, kinetic and potential energy, engine energy and efficiency, road load, "
           "gradient, brakes, accessories, driveline by component, tire slip, net kinetic "
           "energy change, total loss, simulation error, energy conservation %; and, when "
           "diagnosed effects took energy, their line). Every input "
           "is optional and cumulative in J (loss paths positive when dissipating); an "
           "unconnected line reads 0. doc/procedures.md defines each line.",
    .in = in, .n_in = BD_COUNT(in),
};
