<!-- expect: :4: block 'x' (spin_loss): parameter 'w_ref': must be > 0 (got -100) -->
<diagram name="x" format="1">
  <block name="x" type="spin_loss">
    <param name="w_ref" value="-100"/>
  </block>
  <block name="w" type="constant"><param name="value" value="100"/></block>
  <wire from="w" to="x.w"/>
</diagram>
