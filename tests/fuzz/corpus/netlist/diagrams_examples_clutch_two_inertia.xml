<?xml version="1.0" encoding="UTF-8"?>
<!-- clutch_two_inertia.xml: an engine-like inertia driven by a falling torque curve, a friction
     clutch whose capacity is ramped in, dropped and ramped in again, and a load with viscous
     drag. The clutch slips, locks (slip crosses zero), unlocks when its capacity falls below
     the torque it must carry, and locks again; column clutch_locked shows it. Energy: the work
     of the engine torque equals the change of kinetic energy plus the clutch and drag losses;
     tests/unit/test_examples.c checks the lock/unlock sequence and the balance. -->
<diagram name="clutch_two_inertia" format="1">
  <solver type="rk4" step="0.001" stop="10"/>
  <logging file="clutch_two_inertia.csv" decimation="10"/>

  <param name="J_engine" value="0.25" unit="kg*m^2"/>
  <param name="J_load" value="2.0" unit="kg*m^2"/>
  <param name="w_start" value="1000" unit="rpm"/>
  <param name="T_max" value="120" unit="N*m"/>          <!-- torque at standstill -->
  <param name="T_slope" value="0.4" unit="N*m*s"/>      <!-- torque falls 0.4 N*m per rad/s -->
  <param name="drag" value="1.0" unit="N*m*s"/>         <!-- load: T_load = drag * w -->
  <param name="cap_max" value="150" unit="N*m"/>

  <!-- engine torque T = T_max - T_slope * w -->
  <block name="T_max" type="constant"><param name="value" ref="T_max"/></block>
  <block name="T_fall" type="gain"><param name="k" value="-T_slope"/></block>
  <block name="T_engine" type="sum"/>
  <block name="engine" type="inertia"><param name="J" ref="J_engine"/></block>

  <!-- clutch capacity: engage 0.5-1.5 s, release 4.0-4.2 s, engage again 6.0-6.5 s -->
  <block name="clock" type="clock"/>
  <block name="capacity" type="lookup">
    <param name="bp1" value="[0 0.5 1.5 4.0 4.2 6.0 6.5 10]"/>
    <param name="table" value="[0 0 1 1 0 0 1 1] * cap_max"/>
  </block>
  <block name="clutch" type="clutch"><param name="w0" ref="w_start"/></block>

  <block name="drag" type="gain"><param name="k" ref="drag"/></block>
  <block name="load" type="rotating_load"><param name="J" ref="J_load"/></block>

  <wire from="T_max" to="T_engine.u1"/>
  <wire from="T_fall" to="T_engine.u2"/>
  <wire from="T_engine" to="engine.T"/>
  <wire from="engine.T" to="clutch.T"/>
  <wire from="engine.J" to="clutch.J"/>
  <wire from="clutch.w" to="engine.w T_fall"/>
  <wire from="clock" to="capacity"/>
  <wire from="capacity" to="clutch.cap"/>
  <wire from="clutch.T" to="load.T"/>
  <wire from="clutch.J" to="load.J"/>
  <wire from="load.w" to="clutch.w drag"/>
  <wire from="drag" to="load.T_load"/>

  <log signal="clutch.w" as="engine_speed" unit="rpm"/>
  <log signal="load.w" as="load_speed" unit="rpm"/>
  <log signal="capacity" as="clutch_capacity" unit="N*m"/>
  <log signal="clutch.locked" as="clutch_locked"/>
  <log signal="clutch.slip" as="slip" unit="rpm"/>
  <log signal="engine.E" as="engine_work" unit="kJ"/>
  <log signal="clutch.E" as="clutch_loss" unit="kJ"/>
  <log signal="load.E" as="drag_loss" unit="kJ"/>
  <log signal="engine.KE" as="engine_ke" unit="kJ"/>
  <log signal="load.KE" as="load_ke" unit="kJ"/>
</diagram>
