<!-- expect: :5: parameter 'bp1': breakpoints must be strictly increasing -->
<diagram name="x" format="1">
  <block name="u" type="constant"><param name="value" value="0.5"/></block>
  <block name="map" type="lookup">
    <param name="bp1" value="[0 2 1]"/>
    <param name="table" value="[0 1 2]"/>
  </block>
  <wire from="u" to="map.u1"/>
</diagram>
