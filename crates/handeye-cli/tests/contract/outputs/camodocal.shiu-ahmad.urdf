<!-- base_T_sensor from handeye (eye-to-hand setup, method shiu-ahmad); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3531599511576435 -0.3057286852396363 0.6927205087049152" rpy="-0.09650355151784218 0.7588777741888784 2.8822922021761928"/>
</joint>
