<!-- negative velocity limit -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="j1" type="revolute"> <parent link="base"/> <child link="a"/> <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="-2" effort="1"/> </joint>
</robot>
