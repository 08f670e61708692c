<!-- gripper_T_sensor from handeye (eye-in-hand setup, method tsai); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.06999576572730887 -0.03377632422373108 0.11664873903545303" rpy="1.2594298108468838 -0.01419510854631361 -0.7729937595509861"/>
</joint>
