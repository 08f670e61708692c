<!-- base_T_sensor from handeye (eye-to-hand setup, method shiu-ahmad); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6594887033747605 -0.2500386297876071 0.8302855531443731" rpy="-2.503040505652488 -0.012432784646329522 1.2577082805408704"/>
</joint>
