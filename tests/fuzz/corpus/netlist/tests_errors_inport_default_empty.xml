<!-- expect: :4: <inport name="u">: empty default -->
<diagram name="x" format="1">
  <subsystem name="s">
    <inport name="u" default=" "/>
    <outport name="y"/>
    <block name="g" type="gain"/>
    <wire from="u" to="g"/>
    <wire from="g" to="y"/>
  </subsystem>
  <block name="sink" type="gain"/>
  <wire from="s.y" to="sink"/>
</diagram>
