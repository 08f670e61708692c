<!-- gripper_T_sensor from handeye (eye-in-hand setup, method li); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.08055019148875879 -0.013946886417955226 0.12367354465660435" rpy="1.2632799593682318 -0.0054581446506156844 -0.7671703146834467"/>
</joint>
