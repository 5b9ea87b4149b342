<!-- helper of recursive_subsystem.xml -->
<diagram name="recursive_a" format="1">
  <subsystem name="b" src="recursive_b.xml"/>
</diagram>
