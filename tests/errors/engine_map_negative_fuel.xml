<!-- expect: data/engine_negative_fuel.csv:6: column 3 (fuel[g/s]): -0.5 is out of range (a fuel rate must be in 0..1000) -->
<diagram name="x" format="1">
  <block name="w" type="constant"><param name="value" value="200"/></block>
  <block name="eng" type="engine">
    <param name="map" value="data/engine_negative_fuel.csv"/>
    <param name="J" value="0.2"/>
  </block>
  <wire from="w" to="eng.w"/>
  <wire from="w" to="eng.pedal"/>
</diagram>
