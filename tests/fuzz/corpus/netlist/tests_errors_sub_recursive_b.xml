<!-- helper of recursive_subsystem.xml -->
<diagram name="recursive_b" format="1">
  <block name="c" type="clock"/>
  <subsystem name="again" src="recursive_a.xml"/>
</diagram>
