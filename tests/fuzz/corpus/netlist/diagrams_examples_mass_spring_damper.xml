<?xml version="1.0" encoding="UTF-8"?>
<!-- mass_spring_damper.xml: m x'' + c x' + k x = 0 released from x0 at rest.
     Analytic: x(t) = x0 exp(-z w t) (cos(wd t) + z / sqrt(1 - z^2) sin(wd t)), w = sqrt(k/m),
     z = c / (2 sqrt(k m)), wd = w sqrt(1 - z^2). Energy: the kinetic and spring energy plus
     the energy the damper dissipated (integral of c v^2) stays k x0^2 / 2.
     tests/unit/test_examples.c checks both. -->
<diagram name="mass_spring_damper" format="1">
  <solver type="rk4" step="0.001" stop="10"/>
  <logging file="mass_spring_damper.csv" decimation="10"/>

  <param name="m" value="1" unit="kg"/>
  <param name="k" value="4*pi^2" unit="N/m"/>   <!-- 1 Hz undamped -->
  <param name="c" value="0.5" unit="N*s/m"/>
  <param name="x0" value="0.1" unit="m"/>

  <block name="v" type="integrator"/>                                  <!-- v' = a -->
  <block name="x" type="integrator"><param name="x0" ref="x0"/></block> <!-- x' = v -->
  <block name="spring" type="gain"><param name="k" value="-k/m"/></block>
  <block name="damper" type="gain"><param name="k" value="-c/m"/></block>
  <block name="accel" type="sum"/>
  <wire from="accel" to="v.u"/>
  <wire from="v" to="x.u damper"/>
  <wire from="x" to="spring"/>
  <wire from="spring" to="accel.u1"/>
  <wire from="damper" to="accel.u2"/>

  <!-- energy audit: KE + PE + dissipated = k x0^2 / 2 -->
  <block name="v2" type="product"/>
  <block name="x2" type="product"/>
  <block name="ke" type="gain"><param name="k" value="m/2"/></block>
  <block name="pe" type="gain"><param name="k" value="k/2"/></block>
  <block name="p_damp" type="gain"><param name="k" value="c"/></block>
  <block name="e_damp" type="integrator"/>
  <block name="e_total" type="sum"><param name="signs" value="+++"/></block>
  <wire from="v" to="v2.u1 v2.u2"/>
  <wire from="x" to="x2.u1 x2.u2"/>
  <wire from="v2" to="ke p_damp"/>
  <wire from="x2" to="pe"/>
  <wire from="p_damp" to="e_damp.u"/>
  <wire from="ke" to="e_total.u1"/>
  <wire from="pe" to="e_total.u2"/>
  <wire from="e_damp" to="e_total.u3"/>

  <log signal="x" as="x" unit="m"/>
  <log signal="v" as="v" unit="m/s"/>
  <log signal="e_total" as="energy" unit="J"/>
  <log signal="e_damp" as="dissipated" unit="J"/>
</diagram>
