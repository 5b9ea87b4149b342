<!-- expect: :3: bad solver settings: stop (-1) is before start (0) -->
<diagram name="x" format="1">
  <solver step="0.01" stop="-1"/>
  <block name="c" type="clock"/>
</diagram>
