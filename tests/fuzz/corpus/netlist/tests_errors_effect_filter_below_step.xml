<!-- expect: :5: block 'x' (transient_fuel): parameter 'tau': 0.2 s is below half the solver step (0.5 s) -->
<diagram name="x" format="1">
  <solver step="0.5" stop="10"/>
  <block name="x" type="transient_fuel">
    <param name="tau" value="0.2"/>
  </block>
  <block name="w" type="constant"><param name="value" value="100"/></block>
  <wire from="w" to="x.w x.T"/>
</diagram>
