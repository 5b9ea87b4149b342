<?xml version="1.0" encoding="UTF-8"?>
<!-- electrical_conventional.xml: the electrical system and accessories of a conventional vehicle
     (paper, "Electrical & Accessories Subsystems"): four accessory loads, starter, alternator and
     a 12 V battery; the total load torque on the crankshaft and the energies for the audit. -->
<diagram name="electrical_conventional" format="1">
  <description>
    Inputs: engine speed w [rad/s]; regen, the alternator-regen event flag (decelerations,
    upshifts, lockup; used by the future vintage only); crank, the starter command (tie it to 0
    when the engine is running from the start).
    Vintage (paper, "Electrical System &amp; Accessory Loading"): present = a constant 390 W
    electrical load, 65 % alternator efficiency, basic constant-voltage charging; future = 290 W,
    75 %, alternator regen. The generic accessory carries that load (P_generic: set 290 W with
    the future vintage); fan, A/C and power steering
    are placeholders (P_fan electrical, P_ac and P_ps mechanical, default 0).
    Wiring of the bus without algebraic loops: the accessory and starter loads are powers, summed
    into battery.P (the battery solves their current with its terminal voltage) and
    alternator.P_load; the alternator's current, computed from the battery's state outputs V0,
    R0 and I_limit_chg, enters battery.I with a minus sign.
    T_acc = alternator T + accessory T_mech - starter T: a load on the engine (its T_acc input;
    negative while cranking). Energy: the work T_acc*w taken from the crankshaft equals
    E_alternator + E_acc_elec + E_acc_mech + E_starter + E_battery_stored + E_battery_loss.
    While cranking = 1 the transmission must be in neutral.
  </description>
  <param name="vintage" value="present"/>          <!-- alternator: present 65 % basic, future 75 % regen -->
  <param name="P_generic" value="390" unit="W"/>    <!-- paper: present 390 W, future 290 W -->
  <param name="SOC0" value="1"/>
  <param name="displacement" value="2.5" unit="L"/>
  <param name="P_fan" value="0" unit="W"/>
  <param name="P_ac" value="0" unit="W"/>
  <param name="P_ps" value="0" unit="W"/>

  <inport name="w" unit="rad/s"/>
  <inport name="regen"/>
  <inport name="crank"/>
  <outport name="T_acc" unit="N*m"/>
  <outport name="E_alternator" unit="J"/>
  <outport name="E_battery_loss" unit="J"/>
  <outport name="E_battery_stored" unit="J"/>
  <outport name="E_acc_elec" unit="J"/>
  <outport name="E_acc_mech" unit="J"/>
  <outport name="E_starter" unit="J"/>
  <outport name="V" unit="V"/>
  <outport name="SOC"/>
  <outport name="cranking"/>

  <!-- accessory loads -->
  <block name="fan" type="accessory">
    <param name="kind" value="fan"/>
    <param name="P_elec" value="P_fan"/>
  </block>
  <block name="ac" type="accessory">
    <param name="kind" value="ac"/>
    <param name="P_mech" value="P_ac"/>
  </block>
  <block name="power_steering" type="accessory">
    <param name="kind" value="power_steering"/>
    <param name="P_mech" value="P_ps"/>
  </block>
  <block name="generic" type="accessory">
    <param name="kind" value="generic"/>
    <param name="P_elec" ref="P_generic"/>
  </block>
  <wire from="w" to="fan.w ac.w power_steering.w generic.w"/>

  <!-- starter -->
  <block name="starter" type="starter">
    <param name="displacement" value="displacement"/>
  </block>
  <wire from="crank" to="starter.crank"/>
  <wire from="w" to="starter.w"/>

  <!-- the bus: power loads into the battery and the alternator's regulator -->
  <block name="loads" type="sum"><param name="signs" value="+++++"/></block>
  <wire from="fan.P_elec" to="loads.u1"/>
  <wire from="ac.P_elec" to="loads.u2"/>
  <wire from="power_steering.P_elec" to="loads.u3"/>
  <wire from="generic.P_elec" to="loads.u4"/>
  <wire from="starter.P_elec" to="loads.u5"/>

  <block name="alternator" type="alternator">
    <param name="vintage" ref="vintage"/>
  </block>
  <block name="charge" type="gain"><param name="k" value="-1"/></block>
  <block name="battery" type="battery">
    <param name="SOC0" value="SOC0"/>
  </block>
  <wire from="w" to="alternator.w"/>
  <wire from="regen" to="alternator.regen"/>
  <wire from="loads.y" to="alternator.P_load battery.P"/>
  <wire from="battery.V" to="alternator.V starter.V"/>
  <wire from="battery.V0" to="alternator.V0"/>
  <wire from="battery.R0" to="alternator.R0"/>
  <wire from="battery.I_limit_chg" to="alternator.I_chg_max"/>
  <wire from="battery.SOC" to="alternator.SOC"/>
  <wire from="alternator.I" to="charge.u"/>
  <wire from="charge.y" to="battery.I"/>

  <!-- torque on the crankshaft and the energies -->
  <block name="torque" type="sum"><param name="signs" value="+++++-"/></block>
  <wire from="alternator.T" to="torque.u1"/>
  <wire from="fan.T_mech" to="torque.u2"/>
  <wire from="ac.T_mech" to="torque.u3"/>
  <wire from="power_steering.T_mech" to="torque.u4"/>
  <wire from="generic.T_mech" to="torque.u5"/>
  <wire from="starter.T" to="torque.u6"/>
  <wire from="torque.y" to="T_acc"/>

  <block name="acc_elec" type="sum"><param name="signs" value="++++"/></block>
  <wire from="fan.E_elec" to="acc_elec.u1"/>
  <wire from="ac.E_elec" to="acc_elec.u2"/>
  <wire from="power_steering.E_elec" to="acc_elec.u3"/>
  <wire from="generic.E_elec" to="acc_elec.u4"/>
  <block name="acc_mech" type="sum"><param name="signs" value="++++"/></block>
  <wire from="fan.E_mech" to="acc_mech.u1"/>
  <wire from="ac.E_mech" to="acc_mech.u2"/>
  <wire from="power_steering.E_mech" to="acc_mech.u3"/>
  <wire from="generic.E_mech" to="acc_mech.u4"/>

  <wire from="alternator.E_loss" to="E_alternator"/>
  <wire from="battery.E_loss" to="E_battery_loss"/>
  <wire from="battery.E_stored" to="E_battery_stored"/>
  <wire from="acc_elec.y" to="E_acc_elec"/>
  <wire from="acc_mech.y" to="E_acc_mech"/>
  <wire from="starter.E_loss" to="E_starter"/>
  <wire from="battery.V" to="V"/>
  <wire from="battery.SOC" to="SOC"/>
  <wire from="starter.cranking" to="cranking"/>
</diagram>
