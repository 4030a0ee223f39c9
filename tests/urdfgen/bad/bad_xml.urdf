<!-- malformed XML: <link> is closed by </robot> -->
<robot name="r">
  <link name="base">
</robot>
