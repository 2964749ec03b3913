<!-- Refusal fixture for tests/robots/check_refusals.py: the root element is not robot. -->
<model name="bad">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
</model>
