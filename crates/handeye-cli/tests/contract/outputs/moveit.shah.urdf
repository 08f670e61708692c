<!-- base_T_sensor from handeye (eye-to-hand setup, method shah); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="0.6592683239030955 -0.24996476504105197 0.8299703073196463" rpy="-2.5029520012876274 -0.01262603570369281 1.2578830827511762"/>
</joint>
