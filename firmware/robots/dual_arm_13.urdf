<?xml version="1.0"?>
<!-- kinsync robot: spatial dual-arm robot with 13 DoF, the experimental robot of the paper
     (seed 000_aaf2bf24c5cb8e75, Sec. 5.1, Figure 9, Table 4). Units: m, rad.
     Sources of the numbers:
     - Table 4, standard DH: T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) with d_i = 0 and
       a_i = h_i: h1 = 42, h2 = 84, h3 = 84, h4 = 84, h5 = 78, h6 = 71, h7 = 71 mm (Table 4
       prints "h_7" in row 6: it is h6 = 71, docs/planner.md, "The paper, as read here"), written here in meters.
       alpha_i, left arm:  0, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0
       alpha_i, right arm: pi, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0 (the right arm's first alpha is pi)
       The beta_i column of Table 4 is all zero and unused.
     - Row 1 of both arms is the same joint theta_1, the base (the only shared joint, Table 4
       footnote): joint j1, about z at the base origin. Left arm rows 2..7 = j2..j7, right arm
       rows 2..7 = j8..j13.
     - DH to URDF: joint i's frame is the DH frame i-1 rotated by theta_i, so the origin of
       joint i in the previous joint's frame is Tx(a_(i-1)) Rx(alpha_(i-1)) of the previous DH
       row (origin xyz="a 0 0" rpy="alpha 0 0"); every axis is z. For j2 and j8 the previous
       row is row 1 of their arm: a1 = 0.042 with alpha1 = 0 (left) or pi (right).
     - End-effectors ee1 (left) and ee2 (right): last DH row, Tx(h7 = 0.071) Rx(0), fixed to
       j7 resp. j13.
     - Limits (project choice, the paper gives none): position +-2 pi (the wrist rolls of the paper's grasps sit near +-pi), velocity 2.0 rad/s;
       effort is not used by the planner (10 is a placeholder). -->
<robot name="dual_arm_13">
  <link name="base"/>

  <!-- DH row 1 (both arms): theta_1, the shared base joint, at the base origin -->
  <joint name="j1" type="revolute">
    <parent link="base"/> <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link1"/>

  <!-- left arm: DH rows 2..7 = j2..j7 -->
  <!-- DH row 2 (theta_2): origin = row 1 Tx(a1 = h1 = 0.042) Rx(alpha1 = 0) -->
  <joint name="j2" type="revolute">
    <parent link="link1"/> <child link="link2"/>
    <origin xyz="0.042 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link2"/>
  <!-- DH row 3 (theta_3): origin = row 2 Tx(a2 = h2 = 0.084) Rx(alpha2 = pi/2) -->
  <joint name="j3" type="revolute">
    <parent link="link2"/> <child link="link3"/>
    <origin xyz="0.084 0 0" rpy="1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link3"/>
  <!-- DH row 4 (theta_4): origin = row 3 Tx(a3 = h3 = 0.084) Rx(alpha3 = -pi/2) -->
  <joint name="j4" type="revolute">
    <parent link="link3"/> <child link="link4"/>
    <origin xyz="0.084 0 0" rpy="-1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link4"/>
  <!-- DH row 5 (theta_5): origin = row 4 Tx(a4 = h4 = 0.084) Rx(alpha4 = pi/2) -->
  <joint name="j5" type="revolute">
    <parent link="link4"/> <child link="link5"/>
    <origin xyz="0.084 0 0" rpy="1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link5"/>
  <!-- DH row 6 (theta_6): origin = row 5 Tx(a5 = h5 = 0.078) Rx(alpha5 = -pi/2) -->
  <joint name="j6" type="revolute">
    <parent link="link5"/> <child link="link6"/>
    <origin xyz="0.078 0 0" rpy="-1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link6"/>
  <!-- DH row 7 (theta_7): origin = row 6 Tx(a6 = h6 = 0.071) Rx(alpha6 = pi/2) -->
  <joint name="j7" type="revolute">
    <parent link="link6"/> <child link="link7"/>
    <origin xyz="0.071 0 0" rpy="1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link7"/>
  <!-- end-effector 1 (left): row 7 Tx(a7 = h7 = 0.071) Rx(alpha7 = 0) -->
  <joint name="ee1_joint" type="fixed">
    <parent link="link7"/> <child link="ee1"/>
    <origin xyz="0.071 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee1"/>

  <!-- right arm: DH rows 2..7 = j8..j13 -->
  <!-- DH row 2 (theta_2): origin = row 1 Tx(a1 = h1 = 0.042) Rx(alpha1 = pi) -->
  <joint name="j8" type="revolute">
    <parent link="link1"/> <child link="link8"/>
    <origin xyz="0.042 0 0" rpy="3.141592653589793 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link8"/>
  <!-- DH row 3 (theta_3): origin = row 2 Tx(a2 = h2 = 0.084) Rx(alpha2 = pi/2) -->
  <joint name="j9" type="revolute">
    <parent link="link8"/> <child link="link9"/>
    <origin xyz="0.084 0 0" rpy="1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link9"/>
  <!-- DH row 4 (theta_4): origin = row 3 Tx(a3 = h3 = 0.084) Rx(alpha3 = -pi/2) -->
  <joint name="j10" type="revolute">
    <parent link="link9"/> <child link="link10"/>
    <origin xyz="0.084 0 0" rpy="-1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link10"/>
  <!-- DH row 5 (theta_5): origin = row 4 Tx(a4 = h4 = 0.084) Rx(alpha4 = pi/2) -->
  <joint name="j11" type="revolute">
    <parent link="link10"/> <child link="link11"/>
    <origin xyz="0.084 0 0" rpy="1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link11"/>
  <!-- DH row 6 (theta_6): origin = row 5 Tx(a5 = h5 = 0.078) Rx(alpha5 = -pi/2) -->
  <joint name="j12" type="revolute">
    <parent link="link11"/> <child link="link12"/>
    <origin xyz="0.078 0 0" rpy="-1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link12"/>
  <!-- DH row 7 (theta_7): origin = row 6 Tx(a6 = h6 = 0.071) Rx(alpha6 = pi/2) -->
  <joint name="j13" type="revolute">
    <parent link="link12"/> <child link="link13"/>
    <origin xyz="0.071 0 0" rpy="1.5707963267948966 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="10"/>
  </joint>
  <link name="link13"/>
  <!-- end-effector 2 (right): row 7 Tx(a7 = h7 = 0.071) Rx(alpha7 = 0) -->
  <joint name="ee2_joint" type="fixed">
    <parent link="link13"/> <child link="ee2"/>
    <origin xyz="0.071 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee2"/>
</robot>
