<!-- gripper_T_sensor from handeye (eye-in-hand setup, method daniilidis); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.22834408087707095 0.11628221951429589 -3.665206562319934" rpy="-0.0000672802676230249 -0.07501762786681743 2.561570794745832"/>
</joint>
