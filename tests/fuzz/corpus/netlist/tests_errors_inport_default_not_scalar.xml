<!-- expect: :4: subsystem 's': inport 'u': default: expects one number, got 3 -->
<diagram name="x" format="1">
  <subsystem name="s">
    <inport name="u" default="[1 2 3]" width="3"/>
    <outport name="y"/>
    <block name="g" type="gain"/>
    <wire from="u" to="g"/>
    <wire from="g" to="y"/>
  </subsystem>
  <block name="sink" type="gain"/>
  <wire from="s.y" to="sink"/>
</diagram>
