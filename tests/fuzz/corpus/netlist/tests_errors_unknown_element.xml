<!-- expect: :4: unknown element <blok> in <diagram> -->
<diagram name="x" format="1">
  <block name="c" type="clock"/>
  <blok name="d" type="clock"/>
</diagram>
