<!-- gripper_T_sensor from handeye (eye-in-hand setup, method shah); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.06075904931160581 0.05223020292370304 -0.9378027695375457" rpy="0.01296919271713714 -0.06525708959559086 2.3427115518945336"/>
</joint>
