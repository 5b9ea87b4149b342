<!-- expect: data/time_not_increasing.csv:4: not strictly increasing -->
<diagram name="x" format="1">
  <block name="cycle" type="timeseries"><param name="file" value="data/time_not_increasing.csv"/></block>
</diagram>
