<!-- gripper_T_sensor from handeye (eye-in-hand setup, method park); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.016013427320102726 0.042336807443070015 0.01819603699465227" rpy="-0.005149997761969808 -0.07078796363960331 2.7072767888903844"/>
</joint>
