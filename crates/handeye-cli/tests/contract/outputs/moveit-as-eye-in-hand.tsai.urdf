<!-- gripper_T_sensor from handeye (eye-in-hand setup, method tsai); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.018846171060833354 -0.038292328057938745 -0.07474239674527641" rpy="0.004770665492097689 0.04049398931967396 0.03898846237413371"/>
</joint>
