<!-- robot name is not a C identifier -->
<robot name="3-arm">
  <link name="base"/>
</robot>
