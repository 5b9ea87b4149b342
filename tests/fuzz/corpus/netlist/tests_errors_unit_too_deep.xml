<!-- expect: :4: unit nested too deeply -->
<diagram name="x" format="1">
  <!-- 40 nested parentheses in a unit: the unit parser recursed once per level without a limit -->
  <block name="c" type="constant"><param name="value" value="1" unit="((((((((((((((((((((((((((((((((((((((((m))))))))))))))))))))))))))))))))))))))))"/></block>
</diagram>
