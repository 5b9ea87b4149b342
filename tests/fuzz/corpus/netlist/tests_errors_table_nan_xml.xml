<!-- expect: :6: parameter 'table': element 2 is infinite -->
<diagram name="x" format="1">
  <block name="u" type="constant"><param name="value" value="0.5"/></block>
  <block name="map" type="lookup">
    <param name="bp1" value="[0 1 2]"/>
    <param name="table" value="[0 inf 2]"/>
  </block>
  <wire from="u" to="map.u1"/>
</diagram>
