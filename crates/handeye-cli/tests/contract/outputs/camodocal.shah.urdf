<!-- base_T_sensor from handeye (eye-to-hand setup, method shah); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3471128504242469 -0.3049459963350372 0.689160984531831" rpy="-0.09414512953454963 0.7597239558516176 2.8901725324493643"/>
</joint>
