<!-- gripper_T_sensor from handeye (eye-in-hand setup, method park); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.07009700802010066 -0.03410431862230244 0.11672121401447674" rpy="1.2626391179467362 -0.008245315608629317 -0.7729487569295351"/>
</joint>
