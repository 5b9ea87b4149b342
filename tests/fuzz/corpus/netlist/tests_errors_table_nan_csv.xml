<!-- expect: data/table_nan.csv:5: column 3 (fuel_g_per_s): NaN or Inf -->
<diagram name="x" format="1">
  <block name="s" type="constant"><param name="value" value="1500"/></block>
  <block name="t" type="constant"><param name="value" value="50"/></block>
  <block name="map" type="lookup"><param name="file" value="data/table_nan.csv"/></block>
  <wire from="s" to="map.u1"/>
  <wire from="t" to="map.u2"/>
</diagram>
