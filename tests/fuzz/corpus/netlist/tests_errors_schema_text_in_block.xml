<!-- expect(check): :3: schema: -->
<diagram name="x" format="1">
  <block name="c" type="clock">stray text</block>
</diagram>
