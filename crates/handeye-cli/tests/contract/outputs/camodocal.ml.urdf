<!-- base_T_sensor from handeye (eye-to-hand setup, method ml); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3446770758121471 -0.3002471106637104 0.7027193588835067" rpy="-0.06875436727179754 0.7754627570572468 2.9032380990118907"/>
</joint>
