<!-- Refusal fixture for tests/robots/check_refusals.py: a number Python's float() accepts but C and urdfdom do not. -->
<robot name="bad">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="bc" type="revolute">
    <parent link="b"/>
    <child link="c"/>
    <limit lower="-1" upper="1_0" effort="1" velocity="1"/>
  </joint>
</robot>
