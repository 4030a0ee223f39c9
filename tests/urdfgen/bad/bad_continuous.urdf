<!-- continuous joints are not supported -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="wheel" type="continuous"> <parent link="base"/> <child link="a"/> <axis xyz="0 0 1"/> </joint>
</robot>
