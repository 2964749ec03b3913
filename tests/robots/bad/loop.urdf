<!-- Refusal fixture for tests/robots/check_refusals.py: b -> c -> b is a loop in which each link has one parent. -->
<robot name="bad">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="bc" type="revolute">
    <parent link="b"/>
    <child link="c"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="cb" type="revolute">
    <parent link="c"/>
    <child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
