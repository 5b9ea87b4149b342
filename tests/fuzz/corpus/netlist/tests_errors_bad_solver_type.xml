<!-- expect: :3: bad solver settings: unknown solver type 'rk5' -->
<diagram name="x" format="1">
  <solver type="rk5" stop="10"/>
  <block name="c" type="clock"/>
</diagram>
