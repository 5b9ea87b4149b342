<!-- expect: :5: unknown parameter 'gain' -->
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="g" type="gain">
    <param name="gain" value="2"/>
  </block>
  <wire from="c" to="g"/>
</diagram>
