<!-- expect: data/empty.csv:1: empty CSV file -->
<diagram name="x" format="1">
  <block name="cycle" type="timeseries"><param name="file" value="data/empty.csv"/></block>
</diagram>
