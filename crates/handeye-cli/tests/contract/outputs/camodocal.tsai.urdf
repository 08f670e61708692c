<!-- base_T_sensor from handeye (eye-to-hand setup, method tsai); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3536221746510282 -0.30556774823653715 0.692860233518591" rpy="-0.09426175255818171 0.7595631945693238 2.890060580423629"/>
</joint>
