<!-- base_T_sensor from handeye (eye-to-hand setup, method park); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3537029142681616 -0.30553731384515104 0.6929186197199054" rpy="-0.09380321132337796 0.7602162687580123 2.891754725416495"/>
</joint>
