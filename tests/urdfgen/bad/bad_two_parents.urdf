<!-- link c has two parent joints, j1 and j2 -->
<robot name="r">
  <link name="base"/> <link name="b"/> <link name="c"/>
  <joint name="j0" type="fixed"> <parent link="base"/> <child link="b"/> </joint>
  <joint name="j1" type="fixed"> <parent link="base"/> <child link="c"/> </joint>
  <joint name="j2" type="fixed"> <parent link="b"/> <child link="c"/> </joint>
</robot>
