<!-- expect: :3: parameter 'a' depends on itself -->
<diagram name="x" format="1">
  <param name="a" value="2*b"/>
  <param name="b" value="a+1"/>
  <block name="c" type="constant"><param name="value" value="a"/></block>
</diagram>
