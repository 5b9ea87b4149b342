<!-- expect: :4: block 'x': parameter 'gain': 3 is outside its range 0..1.5 (SI units: 1) -->
<diagram name="x" format="1">
  <block name="x" type="cold_start">
    <param name="gain" value="3"/>
  </block>
</diagram>
