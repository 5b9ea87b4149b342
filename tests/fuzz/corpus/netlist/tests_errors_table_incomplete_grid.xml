<!-- expect: data/table_incomplete.csv:4: incomplete grid: no row for (speed_rpm=2000, torque_Nm=100) -->
<diagram name="x" format="1">
  <block name="s" type="constant"><param name="value" value="1500"/></block>
  <block name="t" type="constant"><param name="value" value="50"/></block>
  <block name="map" type="lookup"><param name="file" value="data/table_incomplete.csv"/></block>
  <wire from="s" to="map.u1"/>
  <wire from="t" to="map.u2"/>
</diagram>
