<!-- expect: :3: DTDs (<!DOCTYPE>) are not allowed -->
<?note a processing instruction holding "<!--" hid the DOCTYPE from the old text scan ?>
<!DOCTYPE diagram [ <!ENTITY v "3"> ]>
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="&v;"/></block>
</diagram>
<!-- the "comment" the text scan thought the instruction opened ends here -->
