<?xml version="1.0" encoding="UTF-8"?>
<!-- chassis.xml: vehicle body on the road (ABC road load, grade) and friction brakes (paper,
     "Vehicle Subsystem", "Brakes"). -->
<diagram name="chassis" format="1">
  <param name="etw" value="3625" unit="lb"/>          <!-- dynamic mass: the dyno inertia -->
  <param name="A" value="26.509" unit="lbf"/>
  <param name="B" value="0.19851" unit="lbf/mph"/>
  <param name="C" value="0.016476" unit="lbf/mph^2"/>
  <param name="grade" value="0" unit="rad"/>

  <inport name="F" unit="N"/>
  <inport name="m_eq" unit="kg"/>
  <inport name="brake"/>
  <!-- attach points for diagnosed effects (doc/effects.md); 0 when unconnected -->
  <inport name="F_road" unit="N" default="0"/>      <!-- extra force resisting motion (vehicle_body F_ext) -->
  <inport name="m_extra" unit="kg" default="0"/>    <!-- extra translating mass (vehicle_body m_ext) -->
  <inport name="grade" unit="rad" default="0"/>     <!-- added to the grade parameter -->
  <outport name="v" unit="m/s"/>
  <outport name="x" unit="m"/>
  <outport name="E_road" unit="J"/>
  <outport name="E_brake" unit="J"/>
  <outport name="E_grade" unit="J"/>
  <outport name="KE" unit="J"/>
  <outport name="a" unit="m/s^2"/>                  <!-- acceleration, for diagnosed effects -->
  <outport name="E_ext" unit="J"/>                  <!-- work against F_road, for the audit's effects line -->

  <block name="brakes" type="brake"><param name="mass" ref="etw"/></block>
  <block name="grade_param" type="constant"><param name="value" ref="grade"/></block>
  <block name="road_grade" type="sum"/>
  <block name="body" type="vehicle_body">
    <param name="m_dyn" ref="etw"/>
    <param name="A" ref="A"/>
    <param name="B" ref="B"/>
    <param name="C" ref="C"/>
  </block>
  <wire from="brake" to="brakes.pedal"/>
  <wire from="brakes.F_brake" to="body.F_brake"/>
  <wire from="grade_param" to="road_grade.u1"/>
  <wire from="grade" to="road_grade.u2"/>
  <wire from="road_grade" to="body.grade"/>
  <wire from="F_road" to="body.F_ext"/>
  <wire from="m_extra" to="body.m_ext"/>
  <wire from="F" to="body.F"/>
  <wire from="m_eq" to="body.m_eq"/>
  <wire from="body.v" to="v"/>
  <wire from="body.x" to="x"/>
  <wire from="body.E_road" to="E_road"/>
  <wire from="body.E_brake" to="E_brake"/>
  <wire from="body.E_grade" to="E_grade"/>
  <wire from="body.KE" to="KE"/>
  <wire from="body.a" to="a"/>
  <wire from="body.E_ext" to="E_ext"/>
</diagram>
