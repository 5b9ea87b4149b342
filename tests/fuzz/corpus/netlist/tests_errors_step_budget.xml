<!-- expect: :4: exceed the step budget of 100000000 steps -->
<diagram name="x" format="1">
  <!-- 10^10 steps: refused before the run starts (the default budget is 10^8 steps) -->
  <solver step="0.01" stop="1e8"/>
  <block name="c" type="constant"><param name="value" value="1"/></block>
</diagram>
