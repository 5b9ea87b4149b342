<!-- expect: :5: <outport>: unknown attribute 'default' -->
<diagram name="x" format="1">
  <subsystem name="s">
    <inport name="u" default="0"/>
    <outport name="y" default="0"/>
    <block name="g" type="gain"/>
    <wire from="u" to="g"/>
    <wire from="g" to="y"/>
  </subsystem>
  <block name="sink" type="gain"/>
  <wire from="s.y" to="sink"/>
</diagram>
