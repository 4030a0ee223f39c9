<!-- a joint type URDF does not know -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="j1" type="hinge"> <parent link="base"/> <child link="a"/> </joint>
</robot>
