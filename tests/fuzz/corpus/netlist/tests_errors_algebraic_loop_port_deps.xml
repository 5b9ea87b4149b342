<!-- expect: :7: algebraic loop through 2 blocks (every path through direct-feedthrough inputs; break it with a state such as an integrator or unit_delay): c (ERRDIR/algebraic_loop_port_deps.xml:7), half (ERRDIR/algebraic_loop_port_deps.xml:8) -->
<diagram name="x" format="1">
  <!-- the clutch's torque output reads its capacity input: feeding the torque back into the
       capacity is a real loop, while feeding its speed output back into its torque input
       (as an engine torque curve does) is not -->
  <block name="T" type="constant"><param name="value" value="10"/></block>
  <block name="c" type="clutch"/>
  <block name="half" type="gain"><param name="k" value="0.5"/></block>
  <block name="load" type="rotating_load"><param name="J" value="1"/></block>
  <wire from="T" to="c.T"/>
  <wire from="c.T" to="half load.T"/>
  <wire from="half" to="c.cap"/>
  <wire from="c.J" to="load.J"/>
  <wire from="load.w" to="c.w"/>
</diagram>
