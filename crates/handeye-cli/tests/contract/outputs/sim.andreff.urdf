<!-- gripper_T_sensor from handeye (eye-in-hand setup, method andreff); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="0.07027316387979358 -0.034648275016414924 0.11596351361486652" rpy="1.2598305634778664 -0.004586717487240661 -0.7742592173606604"/>
</joint>
