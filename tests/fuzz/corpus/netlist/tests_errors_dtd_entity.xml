<!-- expect: :2: DTDs (<!DOCTYPE>) are not allowed -->
<!DOCTYPE diagram [ <!ENTITY x SYSTEM "file:///etc/passwd"> ]>
<diagram name="x" format="1">
  <block name="a" type="constant"><param name="value" value="&x;"/></block>
</diagram>
