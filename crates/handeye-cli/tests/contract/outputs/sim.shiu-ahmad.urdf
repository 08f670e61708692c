<!-- gripper_T_sensor from handeye (eye-in-hand setup, method shiu-ahmad); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.07077360574128477 -0.03486554824866926 0.11634963389542896" rpy="1.2544145631808357 -0.01984441576001707 -0.7822646041993221"/>
</joint>
