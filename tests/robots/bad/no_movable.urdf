<!-- Refusal fixture for tests/robots/check_refusals.py: the chain a -> c is all fixed joints. -->
<robot name="bad">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
  <joint name="bc" type="fixed">
    <parent link="b"/>
    <child link="c"/>
  </joint>
</robot>
