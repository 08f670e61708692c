<!-- gripper_T_sensor from handeye (eye-in-hand setup, method andreff); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="tool0_to_camera" type="fixed">
  <parent link="tool0"/>
  <child link="camera"/>
  <origin xyz="-0.021734479807009065 0.04161858784710186 0.018916109601411654" rpy="-0.004576493004987026 -0.0344907621801843 2.8933412197880655"/>
</joint>
