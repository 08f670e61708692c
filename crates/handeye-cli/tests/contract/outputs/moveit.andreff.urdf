<!-- base_T_sensor from handeye (eye-to-hand setup, method andreff); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6594896867144957 -0.2500437169000933 0.8302819138865511" rpy="-2.5029446519108363 -0.012505672413319142 1.2577350497765614"/>
</joint>
