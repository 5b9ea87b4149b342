<!-- expect: sub/recursive_b.xml:4: recursive subsystem: recursive_a.xml -> recursive_b.xml -> recursive_a.xml -->
<diagram name="top" format="1">
  <subsystem name="a" src="sub/recursive_a.xml"/>
</diagram>
