<!-- expect: :3: unparsable expression -->
<diagram name="x" format="1">
  <param name="etw" value="1.015*(3625" unit="lb"/>
  <block name="c" type="constant"><param name="value" value="etw"/></block>
  <block name="g" type="gain"/>
  <wire from="c" to="g"/>
</diagram>
