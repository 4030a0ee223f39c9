<?xml version="1.0"?>
<!-- urdfgen test: spatial robot with a prismatic joint, fixed joints to fold and an unnormalized axis.
     Expected (checked by test_urdfgen.sh): joints j_slide (parent -1), j_turn (parent 0);
     EEs (leaf links in file order) tool on j_turn, camera on j_slide; task_dim 6.
     At zero: tool = Tz(0.5) Rz(pi/2) Tx(0.1) Tz(0.2) Tx(0.3) = (0, 0.4, 0.7),
              camera = Tz(0.5) Rz(pi/2) Tx(0.1) Ty(0.05) = (-0.05, 0.1, 0.5).
     At j_slide = 0.2 (axis along mount x = world y): tool = (0, 0.6, 0.7). -->
<robot name="good_mixed">
  <link name="base"/>
  <link name="mount"/>
  <link name="carriage"/>
  <link name="arm"/>
  <link name="tool"/>
  <link name="camera"/>
  <joint name="mount_joint" type="fixed">
    <parent link="base"/> <child link="mount"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="j_slide" type="prismatic">
    <parent link="mount"/> <child link="carriage"/>
    <origin xyz="0.1 0 0"/> <axis xyz="2 0 0"/>
    <limit lower="-0.2" upper="0.3" velocity="0.5" effort="1"/>
  </joint>
  <joint name="j_turn" type="revolute">
    <parent link="carriage"/> <child link="arm"/>
    <origin xyz="0 0 0.2"/> <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" velocity="1" effort="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="arm"/> <child link="tool"/>
    <origin xyz="0.3 0 0"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="carriage"/> <child link="camera"/>
    <origin xyz="0 0.05 0"/>
  </joint>
</robot>
