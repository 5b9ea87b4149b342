<!-- expect: :4: missing data file -->
<diagram name="x" format="1">
  <block name="cycle" type="timeseries">
    <param name="file" value="data/no_such_cycle.csv"/>
  </block>
</diagram>
