<!-- base_T_sensor from handeye (eye-to-hand setup, method li); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3467786084483355 -0.30536335916420176 0.6893535377024327" rpy="-0.09118899604230728 0.7599080873657023 2.890478193707872"/>
</joint>
