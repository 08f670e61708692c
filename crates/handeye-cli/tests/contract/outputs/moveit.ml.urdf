<!-- base_T_sensor from handeye (eye-to-hand setup, method ml); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6592682782798167 -0.24996855460511064 0.829975436382252" rpy="-2.502953838208513 -0.01258596331188373 1.257816765177591"/>
</joint>
