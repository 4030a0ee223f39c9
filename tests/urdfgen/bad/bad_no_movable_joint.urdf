<!-- only fixed joints: nothing for the planner to move (it was generated with 0 joints) -->
<robot name="r">
  <link name="base"/> <link name="a"/> <link name="tool"/>
  <joint name="f1" type="fixed"> <parent link="base"/> <child link="a"/> <origin xyz="0 0 0.5"/> </joint>
  <joint name="f2" type="fixed"> <parent link="a"/> <child link="tool"/> <origin xyz="0.2 0 0"/> </joint>
</robot>
