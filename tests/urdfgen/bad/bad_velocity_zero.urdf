<!-- velocity limit 0 -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="j1" type="prismatic"> <parent link="base"/> <child link="a"/> <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="0" effort="1"/> </joint>
</robot>
