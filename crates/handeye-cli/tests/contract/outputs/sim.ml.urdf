<!-- gripper_T_sensor from handeye (eye-in-hand setup, method ml); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.08614847548356713 -0.020436637220048747 0.1196364434171711" rpy="1.2806974217342806 0.005674346768326392 -0.786063956612055"/>
</joint>
