<!-- base_T_sensor from handeye (eye-to-hand setup, method tsai); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6594867005705072 -0.2500510799293822 0.8302845970736484" rpy="-2.5029520012852338 -0.012626035285504413 1.257883082249532"/>
</joint>
