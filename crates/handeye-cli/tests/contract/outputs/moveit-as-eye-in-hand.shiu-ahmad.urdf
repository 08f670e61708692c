<!-- gripper_T_sensor from handeye (eye-in-hand setup, method shiu-ahmad); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.0651390434779788 0.01145204288296471 -0.01570247176315185" rpy="-0.05926581275827485 -0.030143395545559674 -2.1157441792711036"/>
</joint>
