/* registry.c: the static table of block types (one line per type, grouped by category). */
#include "blocks.h"

/* sources */
extern const bd_type bk_constant, bk_clock, bk_step, bk_ramp, bk_timeseries;
/* math */
extern const bd_type bk_gain, bk_sum, bk_product, bk_math, bk_minmax, bk_abs;
/* nonlinear */
extern const bd_type bk_saturation, bk_dead_zone, bk_rate_limiter, bk_relay;
/* logic */
extern const bd_type bk_relational, bk_logic;
/* continuous */
extern const bd_type bk_integrator, bk_transfer_function, bk_first_order_lag;
/* discrete */
extern const bd_type bk_unit_delay, bk_memory;
/* controller */
extern const bd_type bk_pid;
/* lookup */
extern const bd_type bk_lookup;
/* routing */
extern const bd_type bk_switch, bk_multiport_switch, bk_mux, bk_demux;
/* sinks */
extern const bd_type bk_log, bk_test_meter, bk_energy_audit;
/* powertrain */
extern const bd_type bk_inertia, bk_clutch, bk_rotating_load, bk_engine;
extern const bd_type bk_tire, bk_vehicle_body, bk_brake, bk_driver;
extern const bd_type bk_alphashift, bk_shift_table, bk_lockup_control;
extern const bd_type bk_torque_converter, bk_gearbox, bk_final_drive;
/* electrical */
extern const bd_type bk_battery, bk_alternator, bk_starter, bk_accessory;
/* effects (alphasim diagnose) */
extern const bd_type bk_cold_start, bk_transient_fuel, bk_dfco_refuel, bk_upshift_fuel;
extern const bd_type bk_accessory_load, bk_mass_offset, bk_road_grade, bk_spin_loss;
extern const bd_type bk_tc_slip, bk_tire_slip, bk_neutral_idle, bk_shift_speed;
extern const bd_type bk_dfco_window;

const bd_type *const bk_registry[] = {
    /* sources */
    &bk_constant,
    &bk_clock,
    &bk_step,
    &bk_ramp,
    &bk_timeseries,
    /* math */
    &bk_gain,
    &bk_sum,
    &bk_product,
    &bk_math,
    &bk_minmax,
    &bk_abs,
    /* nonlinear */
    &bk_saturation,
    &bk_dead_zone,
    &bk_rate_limiter,
    &bk_relay,
    /* logic */
    &bk_relational,
    &bk_logic,
    /* continuous */
    &bk_integrator,
    &bk_transfer_function,
    &bk_first_order_lag,
    /* discrete */
    &bk_unit_delay,
    &bk_memory,
    /* controller */
    &bk_pid,
    /* lookup */
    &bk_lookup,
    /* routing */
    &bk_switch,
    &bk_multiport_switch,
    &bk_mux,
    &bk_demux,
    /* sinks */
    &bk_log,
    &bk_test_meter,
    &bk_energy_audit,
    /* powertrain */
    &bk_inertia,
    &bk_clutch,
    &bk_rotating_load,
    &bk_engine,
    &bk_tire,
    &bk_vehicle_body,
    &bk_brake,
    &bk_driver,
    &bk_alphashift,
    &bk_shift_table,
    &bk_lockup_control,
    &bk_torque_converter,
    &bk_gearbox,
    &bk_final_drive,
    /* electrical */
    &bk_battery,
    &bk_alternator,
    &bk_starter,
    &bk_accessory,
    /* effects */
    &bk_cold_start,
    &bk_transient_fuel,
    &bk_dfco_refuel,
    &bk_upshift_fuel,
    &bk_accessory_load,
    &bk_mass_offset,
    &bk_road_grade,
    &bk_spin_loss,
    &bk_tc_slip,
    &bk_tire_slip,
    &bk_neutral_idle,
    &bk_shift_speed,
    &bk_dfco_window,
    NULL,
};
