<?xml version="1.0" encoding="UTF-8"?>
<!-- driveline_fwd.xml: final drive and driven tires of a front-wheel-drive car (paper,
     "Driveline Subsystem", "Axle Losses", "Tires"). -->
<diagram name="driveline_fwd" format="1">
  <description>
    FWD: the differential's mesh loss is in the transaxle's loss map (paper, "Transmissions &amp;
    Final Drive"), so the final drive here adds none (layout fwd). The tire turns wheel torque
    into force with slip from the force-slip curve; rolling resistance is in the ABC road load.
  </description>
  <param name="ratio" value="2.80"/>
  <param name="radius" value="0.326" unit="m"/>
  <param name="mass" value="3625" unit="lb"/>
  <param name="efficiency" value="0"/>                 <!-- final drive efficiency (0: none here, the FWD transaxle's); tstcar's RWD/AWD rules set it -->
  <param name="J_wheels" value="1.6" unit="kg*m^2"/>  <!-- assumption: two driven 17-18 in wheels with tires, rotors, half shafts -->

  <inport name="T" unit="N*m"/>
  <inport name="J" unit="kg*m^2"/>
  <inport name="v" unit="m/s"/>
  <inport name="slip_gain" default="0"/>            <!-- attach point for diagnosed effects (doc/effects.md): tire slip x (1 + slip_gain) -->
  <outport name="F" unit="N"/>
  <outport name="m_eq" unit="kg"/>
  <outport name="w" unit="rad/s"/>       <!-- transmission output speed -->
  <outport name="E_final_drive" unit="J"/>
  <outport name="E_tire_slip" unit="J"/>
  <outport name="E_rr" unit="J"/>
  <outport name="KE" unit="J"/>

  <block name="final_drive" type="final_drive">
    <param name="ratio" ref="ratio"/>
    <param name="layout" value="fwd"/>
    <param name="efficiency" ref="efficiency"/>
  </block>
  <block name="tire" type="tire">
    <param name="radius" ref="radius"/>
    <param name="mass" ref="mass"/>
    <param name="J_wheel" ref="J_wheels"/>
  </block>
  <wire from="T" to="final_drive.T"/>
  <wire from="J" to="final_drive.J"/>
  <wire from="final_drive.w" to="w"/>
  <wire from="final_drive.T" to="tire.T"/>
  <wire from="final_drive.J" to="tire.J"/>
  <wire from="tire.w" to="final_drive.w"/>
  <wire from="v" to="tire.v"/>
  <wire from="slip_gain" to="tire.slip_gain"/>
  <wire from="tire.F" to="F"/>
  <wire from="tire.m_eq" to="m_eq"/>
  <wire from="final_drive.E_loss" to="E_final_drive"/>
  <wire from="tire.E_slip" to="E_tire_slip"/>
  <wire from="tire.E_rr" to="E_rr"/>
  <block name="ke" type="sum"/>
  <wire from="final_drive.KE" to="ke.u1"/>
  <wire from="tire.KE" to="ke.u2"/>
  <wire from="ke" to="KE"/>
</diagram>
