<!-- expect: :5: subsystem 's': inport 'u': default: unparsable expression -->
<diagram name="x" format="1">
  <subsystem name="s">
    <param name="k" value="2"/>
    <inport name="u" default="k * (1"/>
    <outport name="y"/>
    <block name="g" type="gain"/>
    <wire from="u" to="g"/>
    <wire from="g" to="y"/>
  </subsystem>
  <block name="sink" type="gain"/>
  <wire from="s.y" to="sink"/>
</diagram>
