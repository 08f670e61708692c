<!-- gripper_T_sensor from handeye (eye-in-hand setup, method horaud); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.016902206922511022 0.04230282019021485 0.01829785809078558" rpy="-0.0038841199889019496 -0.06943281272266771 2.730130879277"/>
</joint>
