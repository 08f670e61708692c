<!-- base_T_sensor from handeye (eye-to-hand setup, method horaud); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6594867005619872 -0.2500510799531214 0.8302845970804601" rpy="-2.502952001270056 -0.012626035669176108 1.2578830827290566"/>
</joint>
