<?xml version="1.0" encoding="UTF-8"?>
<!-- tstcar_generic.xml: the generic vehicle of `alphasim tstcar`: one EPA test-car-list row
     becomes these root parameters, set by the rules in src/tstcar/tc_rules.c (doc/tstcar.md).
     The defaults are the 2018 Camry 2.5 L of camry_2018.xml, so this file alone runs as it. -->
<diagram name="tstcar_generic" format="1">
  <description>
    The vehicle of camry_2018.xml with every parameter a test-car-list row decides exposed at
    the root: test weight and target road load; the engine map family and its proportional
    scale; the gearbox (ratios, efficiency, pump loss, shift time, lockup gear); final drive,
    tire radius, final drive efficiency by drive layout; vintage. `alphasim tstcar` sets them
    with --set-style overrides; `alphasim test` sets `cycle`.
  </description>
  <solver type="rk4" step="0.01" start="-5" stop="1369"/>

  <!-- the test: weight and target road load of the row -->
  <param name="cycle" value="../../data/cycles/udds_mph.csv"/>
  <param name="etw" value="3625" unit="lb"/>
  <param name="A_target" value="26.509" unit="lbf"/>
  <param name="B_target" value="0.19851" unit="lbf/mph"/>
  <param name="C_target" value="0.016476" unit="lbf/mph^2"/>
  <!-- neutral-drag adjustment as for the Camry (doc/vehicles.md) -->
  <param name="spin0" value="0.5" unit="N*m"/>
  <param name="spin1" value="0.3[N*m] / 1000[rpm]"/>
  <param name="A" value="A_target - spin0 * final_drive / radius"/>
  <param name="B" value="B_target - spin1 * (final_drive / radius)^2"/>
  <param name="C" value="C_target"/>
  <!-- engine: a measured map resized proportionally (the engine block's scale); the
       converter's rating torque, the displacement (starter) and the inertia follow the scale -->
  <param name="engine_map" value="../../data/engines/2018_Toyota_2.5L_A25A-FKS_map.csv"/>
  <param name="engine_scale" value="1"/>
  <param name="map_max_torque" value="246" unit="N*m"/>         <!-- the map's highest torque -->
  <param name="map_displacement" value="2.487" unit="L"/>
  <param name="engine_max_torque" value="map_max_torque * engine_scale"/>
  <param name="displacement" value="map_displacement * engine_scale"/>
  <param name="engine_J" value="0.17[kg*m^2] * engine_scale"/>
  <param name="idle_speed" value="650" unit="rpm"/>
  <!-- the family's fuel relative to its measured engine (tstcar's calibration, doc/tstcar.md) -->
  <param name="fuel_factor" value="1"/>
  <!-- gearbox and driveline -->
  <param name="ratios" value="[5.519 3.184 2.050 1.492 1.235 1.000 0.801 0.673]"/>
  <param name="final_drive" value="2.80"/>
  <param name="radius" value="0.326" unit="m"/>
  <param name="tx_efficiency" value="0.965"/>                    <!-- gearbox torque efficiency -->
  <param name="pump_scale" value="1"/>                          <!-- x the Camry's pump loss -->
  <param name="shift_time" value="0.5" unit="s"/>
  <param name="locked_gear" value="-1"/>                        <!-- -1: from the vintage -->
  <!-- a clutch launch (manuals, DCTs): with locked_gear 1, the coupling stays open until the
       engine would turn at launch_speed in first gear (0: no such limit) -->
  <param name="launch_speed" value="0" unit="rpm"/>
  <param name="fd_efficiency" value="0"/>                       <!-- 0: FWD, in the transaxle -->
  <param name="J_wheels" value="1.6" unit="kg*m^2"/>
  <!-- offset of ALPHAshift's minimum engine speeds (a manual's prescribed shift points) -->
  <param name="shift_offset" value="0" unit="rpm"/>
  <param name="vintage" value="future"/>
  <param name="electrical_vintage" value="present"/>
  <param name="electrical_load" value="260" unit="W"/>
  <param name="battery_SOC0" value="1"/>

  <subsystem name="vehicle" src="../subsystems/vehicle_conventional_at.xml">
    <param name="tx_efficiency" ref="tx_efficiency"/>
    <param name="tx_pump_loss" value="pump_scale * [1.0 1.4 1.8 2.6 3.6]"/>
    <param name="tx_shift_time" ref="shift_time"/>
    <param name="tx_locked_gear" ref="locked_gear"/>
    <param name="tx_lock_v_min" value="launch_speed * radius / (ratios(1) * final_drive)"/>
    <param name="fd_efficiency" ref="fd_efficiency"/>
    <param name="J_wheels" ref="J_wheels"/>
  </subsystem>
  <block name="shift_offset" type="constant"><param name="value" ref="shift_offset"/></block>
  <wire from="shift_offset" to="vehicle.shift_dw"/>
  <block name="fuel_adj" type="constant"><param name="value" value="fuel_factor - 1"/></block>
  <wire from="fuel_adj" to="vehicle.fuel_adj"/>

  <!-- time series (the names alphasim plot expects) -->
  <log signal="vehicle.v_target" as="target" unit="mph"/>
  <log signal="vehicle.v" as="speed" unit="mph"/>
  <log signal="vehicle.gear" as="gear"/>
  <log signal="vehicle.lockup" as="lockup"/>
  <log signal="vehicle.m_fuel" as="fuel_cum" unit="g"/>
  <log signal="vehicle.w_engine" as="engine_speed" unit="rpm"/>
  <log signal="vehicle.T_engine" as="engine_torque" unit="N*m"/>
</diagram>
