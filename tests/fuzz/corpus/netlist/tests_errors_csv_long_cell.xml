<!-- expect: data/long_cell.csv:3: column 2 (v[m/s]): not a number 'this cell is not a number and goes on we...' (read by block 't' -->
<diagram name="x" format="1">
  <block name="t" type="timeseries"><param name="file" value="data/long_cell.csv"/></block>
</diagram>
