<!-- base_T_sensor from handeye (eye-to-hand setup, method daniilidis); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3564977479140938 -0.30605195586122363 0.6948233361621423" rpy="-0.09174953199437366 0.7600330657893775 2.890583839684339"/>
</joint>
