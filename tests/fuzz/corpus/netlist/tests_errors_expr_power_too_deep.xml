<!-- expect: :4: expression nested too deeply -->
<diagram name="x" format="1">
  <!-- a right-associative chain of 100 "^": the parser recursed once per "^" without a limit -->
  <block name="c" type="constant"><param name="value" value="1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1^1"/></block>
</diagram>
