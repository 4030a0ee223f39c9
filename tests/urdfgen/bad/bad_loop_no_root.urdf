<!-- every link has a parent: the joints form a loop and there is no root -->
<robot name="r">
  <link name="a"/> <link name="b"/>
  <joint name="ja" type="fixed"> <parent link="a"/> <child link="b"/> </joint>
  <joint name="jb" type="fixed"> <parent link="b"/> <child link="a"/> </joint>
</robot>
