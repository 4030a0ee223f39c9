<!-- an axis whose length overflows a double (each component is finite) -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="j1" type="revolute"> <parent link="base"/> <child link="a"/> <axis xyz="1.7e308 1.7e308 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/> </joint>
</robot>
