<!-- expect: :3: bad solver settings: step must be > 0 -->
<diagram name="x" format="1">
  <solver step="0" stop="10"/>
  <block name="c" type="clock"/>
</diagram>
