<!-- link stray is connected to nothing: a second root -->
<robot name="r">
  <link name="base"/> <link name="a"/> <link name="stray"/>
  <joint name="j1" type="fixed"> <parent link="base"/> <child link="a"/> </joint>
</robot>
