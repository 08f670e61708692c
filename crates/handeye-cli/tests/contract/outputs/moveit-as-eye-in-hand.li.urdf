<!-- gripper_T_sensor from handeye (eye-in-hand setup, method li); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.08050358010718776 0.016389834643322308 -1.043995814617275" rpy="-0.0020182413282411583 -0.002827297517157487 -1.8118248025146684"/>
</joint>
