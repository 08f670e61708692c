<!-- gripper_T_sensor from handeye (eye-in-hand setup, method ml); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.07756918085897502 0.055263034785103055 -0.6898705389554975" rpy="-0.034339715580585274 -0.062016755991571616 -3.061722737439049"/>
</joint>
