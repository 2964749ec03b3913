<!-- Refusal fixture for tests/robots/check_refusals.py: a valid tree a -> b, a -> c; used with a missing root/tip and a tip on another branch. -->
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
  <joint name="ac" type="revolute">
    <parent link="a"/>
    <child link="c"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
