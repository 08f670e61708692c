<!-- base_T_sensor from handeye (eye-to-hand setup, method daniilidis); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.659358497172446 -0.24999560292842454 0.8300672704860261" rpy="-2.5028938433806527 -0.01232988454918115 1.257465428943902"/>
</joint>
