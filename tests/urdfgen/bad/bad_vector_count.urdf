<!-- two numbers where urdfdom wants three: reported through urdfdom (console_bridge) -->
<robot name="r">
  <link name="base"/> <link name="a"/>
  <joint name="j1" type="revolute"> <parent link="base"/> <child link="a"/>
    <origin xyz="0.5 0"/> <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/> </joint>
</robot>
