<!-- expect: data/ragged.csv:4: ragged row: 3 fields, the header has 2 columns -->
<diagram name="x" format="1">
  <block name="cycle" type="timeseries"><param name="file" value="data/ragged.csv"/></block>
</diagram>
