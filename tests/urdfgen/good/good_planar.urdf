<?xml version="1.0"?>
<!-- urdfgen test: planar robot with a revolute joint about -z, a prismatic joint in the xy plane,
     and frames rotated about z only. Expected: task_dim 3, parents [-1, 0], one EE "tip" on j2.
     At zero: tip = (1, 2, 0) + Rz(0.5) (0.5, 0, 0) = (1.438791, 2.239713, 0). -->
<robot name="good_planar">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="tip"/>
  <joint name="j1" type="revolute">
    <parent link="base"/> <child link="a"/>
    <origin xyz="1 2 0" rpy="0 0 0.5"/> <axis xyz="0 0 -1"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="a"/> <child link="b"/>
    <axis xyz="1 1 0"/>
    <limit lower="0" upper="0.4" velocity="0.25" effort="1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="b"/> <child link="tip"/>
    <origin xyz="0.5 0 0" rpy="0 0 -0.5"/>
  </joint>
</robot>
