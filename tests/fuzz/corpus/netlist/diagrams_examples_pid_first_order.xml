<?xml version="1.0" encoding="UTF-8"?>
<!-- pid_first_order.xml: a first-order plant under PI(D) control, set-point step at t = 1 s.
     With Ki = Kp / tau the controller zero cancels the plant pole, so the closed loop is first
     order with time constant tau / (K * Kp): y(t) = r (1 - exp(-(t - 1) / tau_cl)).
     tests/unit/test_examples.c checks the run against that solution. -->
<diagram name="pid_first_order" format="1">
  <description>First-order plant K/(tau s + 1) under PI control with pole-zero cancellation.</description>
  <solver type="rk4" step="0.01" stop="6"/>
  <logging file="pid_first_order.csv"/>

  <param name="tau" value="2" unit="s"/>     <!-- plant time constant -->
  <param name="K" value="1.5"/>              <!-- plant gain -->
  <param name="Kp" value="2"/>
  <param name="Ki" value="Kp / tau"/>        <!-- cancels the plant pole -->
  <param name="r" value="1"/>                <!-- set point after the step -->

  <block name="setpoint" type="step">
    <param name="time" value="1"/>
    <param name="before" value="0"/>
    <param name="after" value="r"/>
  </block>
  <block name="error" type="sum"><param name="signs" value="+-"/></block>
  <block name="controller" type="pid">
    <param name="Kp" ref="Kp"/>
    <param name="Ki" ref="Ki"/>
    <param name="Kd" value="0"/>
  </block>
  <block name="plant" type="first_order_lag">
    <param name="tau" ref="tau"/>
    <param name="gain" ref="K"/>
  </block>

  <wire from="setpoint" to="error.u1"/>
  <wire from="plant" to="error.u2"/>
  <wire from="error" to="controller"/>
  <wire from="controller" to="plant"/>

  <log signal="setpoint" as="r"/>
  <log signal="plant" as="y"/>
  <log signal="controller" as="u"/>
</diagram>
