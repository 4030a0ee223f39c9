<!-- planar joints are not supported -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="slide2d" type="planar"> <parent link="base"/> <child link="a"/> <axis xyz="0 0 1"/> </joint>
</robot>
