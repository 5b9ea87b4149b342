<!-- expect: :6: width mismatch: 'r.y' is 2 wide but input 'i.reset' (integrator) takes 1 -->
<diagram name="x" format="1">
  <block name="r" type="constant"><param name="value" value="[0 1]"/></block>
  <block name="i" type="integrator"><param name="reset" value="rising"/></block>
  <wire from="r" to="i.u"/>
  <wire from="r" to="i.reset"/>
</diagram>
