<!-- expect: :4: unknown block type 'gainz' -->
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="g" type="gainz"><param name="k" value="2"/></block>
  <wire from="c" to="g"/>
</diagram>
