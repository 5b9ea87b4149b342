<!-- expect: :4: unknown unit 'furlongs' -->
<diagram name="x" format="1">
  <block name="w" type="rotating_load">
    <param name="J" value="1" unit="furlongs"/>
  </block>
  <block name="t" type="constant"><param name="value" value="1"/></block>
  <wire from="t" to="w.T"/>
</diagram>
