<!-- gripper_T_sensor from handeye (eye-in-hand setup, method horaud); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.07028097067818105 -0.03437839060979954 0.11666387620757222" rpy="1.2620417861100373 -0.008532937427195872 -0.77489047576826"/>
</joint>
