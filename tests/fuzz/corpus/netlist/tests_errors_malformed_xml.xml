<!-- expect: :5: malformed XML -->
<diagram name="bad" format="1">
  <block name="a" type="constant">
    <param name="value" value="1"/>
  </blok>
</diagram>
