<?xml version="1.0"?>
<!-- The thesis's planar two-link arm (§2, (2.10), (4.1), (4.3); digest §2): point masses
     m1 = 4.0 kg and m2 = 0.5 kg at the ends of links of length l1 = l2 = 0.5 m, no link inertia.
     The arm moves in the base x-z plane, gravity (0, 0, -9.81) in the plane. Both joint axes are
     -y, so q1 is the angle of link 1 from the base x axis towards +z (up) and q2 the angle of
     link 2 from link 1, the angles of (4.1) (G = g [th4 cos(q1+q2) + th5 cos q1, th4 cos(q1+q2)]).
     Continuous joints: the thesis states no joint limits (the config's tau_max applies).
     Load with base_link "base", tip_link "link2". -->
<robot name="two_link">
  <link name="base"/>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link1">
    <!-- m1 at the end of link 1 (x = l1 in link 1's frame) -->
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link2">
    <!-- m2 at the end of link 2 (x = l2 in link 2's frame) -->
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
