<!-- expect: :4: algebraic loop through 3 blocks (every path through direct-feedthrough inputs; break it with a state such as an integrator or unit_delay): a (ERRDIR/algebraic_loop.xml:4), b (ERRDIR/algebraic_loop.xml:5), s (ERRDIR/algebraic_loop.xml:6) -->
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="a" type="gain"><param name="k" value="0.5"/></block>
  <block name="b" type="gain"><param name="k" value="0.5"/></block>
  <block name="s" type="sum"/>
  <wire from="c" to="s.u1"/>
  <wire from="s" to="a"/>
  <wire from="a" to="b"/>
  <wire from="b" to="s.u2"/>
</diagram>
