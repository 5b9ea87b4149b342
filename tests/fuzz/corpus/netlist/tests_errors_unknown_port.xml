<!-- expect: :5: has no input port 'in' -->
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="g" type="gain"/>
  <wire from="c" to="g.in"/>
</diagram>
