<?xml version="1.0" encoding="UTF-8"?>
<!-- driver_cycle.xml: the drive cycle and the driver that follows it (paper: a PI driver with
     look-ahead; ALPHA's defaults Kp 1, Ki 3, look-ahead 0.25 s). -->
<diagram name="driver_cycle" format="1">
  <description>
    The cycle CSV (time and speed columns, units in the header) is read twice: at the current
    time (the target the speed tolerance is checked against) and 0.25 s ahead (what the driver
    aims at). The driver asks for an acceleration (the cycle's, plus PI on the speed error) and
    turns it into accelerator and brake pedals with the force that acceleration needs (mass and
    road load) between the tractive force at released and at full accelerator (F_min, F_max).
  </description>
  <param name="cycle" value="../../data/cycles/udds_mph.csv"/>
  <param name="lookahead" value="0.25" unit="s"/>  <!-- ALPHA's driver look-ahead -->
  <!-- PI on the speed error, in m/s^2 per m/s and per m. ALPHA's defaults (Kp 1, Ki 3) are for
       its own units; read as accelerations they give a damping ratio of 0.29 here (a visible
       oscillation), so the gains are an assumption: Kp 2, Ki 1 (damping 1, doc/vehicles.md) -->
  <param name="Kp" value="2"/>
  <param name="Ki" value="1"/>
  <param name="mass" value="3625" unit="lb"/>       <!-- for the force the demanded acceleration needs -->
  <param name="A" value="26.509" unit="lbf"/>       <!-- road load for the feed-forward -->
  <param name="B" value="0.19851" unit="lbf/mph"/>
  <param name="C" value="0.016476" unit="lbf/mph^2"/>

  <inport name="v" unit="m/s"/>
  <inport name="F_max" unit="N"/>   <!-- tractive force at full / released accelerator -->
  <inport name="F_min" unit="N"/>
  <outport name="v_target" unit="m/s"/>
  <outport name="accel"/>
  <outport name="brake"/>
  <outport name="F_dem" unit="N"/>   <!-- tractive force asked for, for the gear selection -->

  <block name="target" type="timeseries">
    <param name="file" ref="cycle"/>
    <param name="columns" value="speed"/>
  </block>
  <block name="ahead" type="timeseries">
    <param name="file" ref="cycle"/>
    <param name="columns" value="speed"/>
    <param name="offset" value="-lookahead"/>
  </block>
  <block name="driver" type="driver">
    <param name="demand" value="acceleration"/>
    <param name="Kp" ref="Kp"/>
    <param name="Ki" ref="Ki"/>
    <param name="mass" value="mass"/>
    <param name="A" value="A"/>
    <param name="B" value="B"/>
    <param name="C" value="C"/>
  </block>

  <wire from="ahead.speed" to="driver.v_ahead"/>
  <wire from="v" to="driver.v"/>
  <wire from="F_max" to="driver.F_max"/>
  <wire from="F_min" to="driver.F_min"/>
  <wire from="target.speed" to="v_target"/>
  <wire from="driver.accel" to="accel"/>
  <wire from="driver.brake" to="brake"/>
  <wire from="driver.F_dem" to="F_dem"/>
</diagram>
