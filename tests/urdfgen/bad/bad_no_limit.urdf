<!-- revolute joint without <limit> -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="j1" type="revolute"> <parent link="base"/> <child link="a"/> <axis xyz="0 0 1"/> </joint>
</robot>
