<!-- expect: :7: input 'g.u' has two drivers (the first wire is on line 6) -->
<diagram name="x" format="1">
  <block name="a" type="constant"><param name="value" value="1"/></block>
  <block name="b" type="constant"><param name="value" value="2"/></block>
  <block name="g" type="gain"/>
  <wire from="a" to="g.u"/>
  <wire from="b" to="g.u"/>
</diagram>
