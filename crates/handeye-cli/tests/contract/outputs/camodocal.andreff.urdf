<!-- base_T_sensor from handeye (eye-to-hand setup, method andreff); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->
<joint name="base_link_to_camera" type="fixed">
  <parent link="base_link"/>
  <child link="camera"/>
  <origin xyz="1.3530248114724115 -0.3050057239472059 0.6937212732132296" rpy="-0.08587564352897083 0.7591917456659065 2.8930088428858878"/>
</joint>
