<!-- joint j1 names a child link that does not exist -->
<robot name="r">
  <link name="base"/>
  <joint name="j1" type="revolute"> <parent link="base"/> <child link="ghost"/> <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/> </joint>
</robot>
