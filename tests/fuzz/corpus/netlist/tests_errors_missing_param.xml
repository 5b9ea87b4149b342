<!-- expect: :3: missing required parameter 'value' -->
<diagram name="x" format="1">
  <block name="c" type="constant"/>
  <block name="g" type="gain"/>
  <wire from="c" to="g"/>
</diagram>
