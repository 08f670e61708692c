<!-- gripper_T_sensor from handeye (eye-in-hand setup, method daniilidis); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.07347555391853053 -0.028545113662919057 0.1188093818543333" rpy="1.2625526275348362 -0.008788163900738007 -0.7759958067064416"/>
</joint>
