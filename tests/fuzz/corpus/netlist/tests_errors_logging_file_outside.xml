<!-- expect: :3: <logging file="../escaped.csv">: a diagram may only write below its own directory -->
<diagram name="x" format="1">
  <logging file="../escaped.csv"/>
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <log signal="c"/>
</diagram>
