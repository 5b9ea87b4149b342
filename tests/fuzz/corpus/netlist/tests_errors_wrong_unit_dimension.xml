<!-- expect: :4: unit 'lbf' does not fit (expects kg*m^2) -->
<diagram name="x" format="1">
  <block name="w" type="rotating_load">
    <param name="J" value="1" unit="lbf"/>
  </block>
  <block name="t" type="constant"><param name="value" value="1"/></block>
  <wire from="t" to="w.T"/>
</diagram>
