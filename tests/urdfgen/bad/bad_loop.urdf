<!-- joints ja and jb form a loop a -> b -> a that the root does not reach -->
<robot name="r">
  <link name="base"/> <link name="a"/> <link name="b"/>
  <joint name="ja" type="fixed"> <parent link="a"/> <child link="b"/> </joint>
  <joint name="jb" type="fixed"> <parent link="b"/> <child link="a"/> </joint>
</robot>
