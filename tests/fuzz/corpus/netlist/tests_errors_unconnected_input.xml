<!-- expect: :4: input 'u2' is not connected -->
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="s" type="sum"><param name="signs" value="+-"/></block>
  <wire from="c" to="s.u1"/>
</diagram>
