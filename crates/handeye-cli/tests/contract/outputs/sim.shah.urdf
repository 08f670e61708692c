<!-- gripper_T_sensor from handeye (eye-in-hand setup, method shah); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.08296830930952886 -0.01679678976807939 0.12354356590917212" rpy="1.2621627420218022 -0.00839830198338707 -0.7749539457179837"/>
</joint>
