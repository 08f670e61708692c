<!-- base_T_sensor from handeye (eye-to-hand setup, method li); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6592525832383936 -0.24997655745284952 0.8299735289445447" rpy="-2.5029607901327977 -0.012468728788293677 1.2576168553360896"/>
</joint>
