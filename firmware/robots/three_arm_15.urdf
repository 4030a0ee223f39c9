<?xml version="1.0"?>
<!-- kinsync robot: planar three-arm robot with 15 DoF, the simulation robot of the paper
     (seed 000_aaf2bf24c5cb8e75, Sec. 4, Figure 6, Table 1). Units: m, rad.
     Sources of the numbers:
     - Link lengths l1..l15: Table 1. l1 = 1.18, all others 0.88. Table 1 prints l7, l11,
       l15 = 57.85 m: typos (the targets of Sec. 4 would be unreachable), 0.88 used, as in
       docs/planner.md "The paper, as read here".
     - Topology (Figure 6 is missing from the text, docs/planner.md): a serial trunk of 3
       revolute joints j1..j3 (links l1..l3); its tip, the sub-base, carries three planar arms
       of 4 revolute joints each: arm 1 = j4..j7 (l4..l7), arm 2 = j8..j11 (l8..l11),
       arm 3 = j12..j15 (l12..l15). Joint ji is the paper's theta_i.
     - Geometry convention (project choice): every joint rotates about z; link li lies along
       the x axis of joint ji's frame, so the next joint (or the end-effector) sits at
       (li, 0, 0) in ji's frame. All arms are straight along x at theta = 0.
     - End-effectors ee1, ee2, ee3: tips of the arms, (l7 | l11 | l15, 0, 0) from j7 | j11 | j15.
     - Limits (project choice, the paper gives none): position +-pi, velocity 2.0 rad/s;
       effort is not used by the planner (10 is a placeholder).
     Table 2 (initial angles) is scenario data and lives with the scenario, not here. -->
<robot name="three_arm_15">
  <link name="base"/>

  <!-- trunk: j1 at the base origin, then l1 = 1.18, l2 = 0.88 -->
  <joint name="j1" type="revolute">
    <parent link="base"/> <child link="l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l1"/>
  <!-- l1 = 1.18 (Table 1) -->
  <joint name="j2" type="revolute">
    <parent link="l1"/> <child link="l2"/>
    <origin xyz="1.18 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l2"/>
  <!-- l2 = 0.88 -->
  <joint name="j3" type="revolute">
    <parent link="l2"/> <child link="l3"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l3"/>

  <!-- arm 1: j4..j7; j4 sits at the sub-base, l3 = 0.88 from j3 -->
  <joint name="j4" type="revolute">
    <parent link="l3"/> <child link="l4"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l4"/>
  <!-- l4 = 0.88 -->
  <joint name="j5" type="revolute">
    <parent link="l4"/> <child link="l5"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l5"/>
  <!-- l5 = 0.88 -->
  <joint name="j6" type="revolute">
    <parent link="l5"/> <child link="l6"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l6"/>
  <!-- l6 = 0.88 -->
  <joint name="j7" type="revolute">
    <parent link="l6"/> <child link="l7"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l7"/>
  <!-- end-effector 1: l7 = 0.88 (Table 1 prints 57.85: typo) -->
  <joint name="ee1_joint" type="fixed">
    <parent link="l7"/> <child link="ee1"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee1"/>

  <!-- arm 2: j8..j11; j8 sits at the sub-base, l3 = 0.88 from j3 -->
  <joint name="j8" type="revolute">
    <parent link="l3"/> <child link="l8"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l8"/>
  <!-- l8 = 0.88 -->
  <joint name="j9" type="revolute">
    <parent link="l8"/> <child link="l9"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l9"/>
  <!-- l9 = 0.88 -->
  <joint name="j10" type="revolute">
    <parent link="l9"/> <child link="l10"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l10"/>
  <!-- l10 = 0.88 -->
  <joint name="j11" type="revolute">
    <parent link="l10"/> <child link="l11"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l11"/>
  <!-- end-effector 2: l11 = 0.88 (Table 1 prints 57.85: typo) -->
  <joint name="ee2_joint" type="fixed">
    <parent link="l11"/> <child link="ee2"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee2"/>

  <!-- arm 3: j12..j15; j12 sits at the sub-base, l3 = 0.88 from j3 -->
  <joint name="j12" type="revolute">
    <parent link="l3"/> <child link="l12"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l12"/>
  <!-- l12 = 0.88 -->
  <joint name="j13" type="revolute">
    <parent link="l12"/> <child link="l13"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l13"/>
  <!-- l13 = 0.88 -->
  <joint name="j14" type="revolute">
    <parent link="l13"/> <child link="l14"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l14"/>
  <!-- l14 = 0.88 -->
  <joint name="j15" type="revolute">
    <parent link="l14"/> <child link="l15"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="2.0" effort="10"/>
  </joint>
  <link name="l15"/>
  <!-- end-effector 3: l15 = 0.88 (Table 1 prints 57.85: typo) -->
  <joint name="ee3_joint" type="fixed">
    <parent link="l15"/> <child link="ee3"/>
    <origin xyz="0.88 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee3"/>
</robot>
