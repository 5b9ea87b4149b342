<!-- expect: :4: parameter 'lag' is in 'm', which does not fit tau of block 'f' (expects s; used at -->
<diagram name="x" format="1">
  <!-- a time constant written in metres: the error is where the unit was written -->
  <param name="lag" value="2" unit="m"/>
  <param name="tau_f" ref="lag"/>
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="f" type="first_order_lag"><param name="tau" ref="tau_f"/></block>
  <wire from="c" to="f"/>
</diagram>
