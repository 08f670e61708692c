<!-- base_T_sensor from handeye (eye-to-hand setup, method park); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6594867483407907 -0.25005194731233615 0.8302841722656049" rpy="-2.5029396848269307 -0.012638920385602657 1.257888484218179"/>
</joint>
