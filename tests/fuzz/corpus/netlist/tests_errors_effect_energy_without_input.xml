<!-- expect: :4: block 'x' (cold_start): parameter 'basis': 'energy' needs input 'E' (the engine's cumulative brake work, E_brake) wired -->
<diagram name="x" format="1">
  <block name="x" type="cold_start">
    <param name="basis" value="energy"/>
  </block>
</diagram>
