<!-- base_T_sensor from handeye (eye-to-hand setup, method horaud); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3536234459552612 -0.305568223837578 0.6928593171740343" rpy="-0.09426922259277622 0.7595639384815183 2.890066209245919"/>
</joint>
