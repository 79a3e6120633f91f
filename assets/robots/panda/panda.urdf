<?xml version="1.0"?>
<!-- Franka Emika Panda, written for mops from Franka's published kinematics (modified DH parameters,
     joint limits and maximum velocities; shared/reference/mops-reference.md §11). Joint i's origin is
     Rx(alpha) * Tx(a) * Tz(d) of row i, i.e. xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0).
     Collision geometry is ours, chosen to cover the links: mops reads each collision <cylinder> as a capsule
     (the cylinder plus hemispherical caps), the usual shape for trajectory optimisation.
     The hand sits on the flange (0.107 m along joint 7's z) rotated -pi/4 about z; panda_tcp is the point
     between the fingertips, 0.1034 m along the flange z; its z axis points away from the wrist. -->
<robot name="panda">
  <link name="panda_link0">
    <collision><origin xyz="-0.04 0 0.095" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.09"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <collision><origin xyz="0 0 -0.105" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.17"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <collision><origin xyz="0 -0.095 -0.02" rpy="0 1.3633 -1.5708"/><geometry><cylinder radius="0.075" length="0.194165"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <collision><origin xyz="0 0 -0.085" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.15"/></geometry></collision>
    <collision><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.04"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <collision><origin xyz="-0.04125 0.06 0" rpy="0 1.5708 2.17308"/><geometry><cylinder radius="0.07" length="0.145624"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <collision><origin xyz="0 0.065 -0.16" rpy="0 0.14889 1.5708"/><geometry><cylinder radius="0.06" length="0.202237"/></geometry></collision>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.08"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <collision><origin xyz="0.044 0 -0.01" rpy="0 1.34732 0"/><geometry><cylinder radius="0.06" length="0.0902441"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <collision><origin xyz="0 0 0.045" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.09"/></geometry></collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="87"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="87"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="87"/>
  </joint>
  <link name="panda_link8">
  </link>
  <joint name="panda_joint8" type="fixed"><parent link="panda_link7"/><child link="panda_link8"/><origin xyz="0 0 0.107" rpy="0 0 0"/></joint>
  <link name="panda_hand">
    <collision><origin xyz="0 0 0.04" rpy="0 1.5708 1.5708"/><geometry><cylinder radius="0.035" length="0.15"/></geometry></collision>
  </link>
  <joint name="panda_hand_joint" type="fixed"><parent link="panda_link8"/><child link="panda_hand"/><origin xyz="0 0 0" rpy="0 0 -0.7853981634"/></joint>
  <link name="panda_leftfinger">
    <collision><origin xyz="0 0.012 0.045" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <link name="panda_rightfinger">
    <collision><origin xyz="0 -0.012 0.045" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="panda_finger_joint1" type="prismatic"><parent link="panda_hand"/><child link="panda_leftfinger"/><origin xyz="0 0 0.0584" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="0.2" effort="20"/></joint>
  <joint name="panda_finger_joint2" type="prismatic"><parent link="panda_hand"/><child link="panda_rightfinger"/><origin xyz="0 0 0.0584" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" velocity="0.2" effort="20"/><mimic joint="panda_finger_joint1"/></joint>
  <link name="panda_tcp">
  </link>
  <joint name="panda_tcp_joint" type="fixed"><parent link="panda_hand"/><child link="panda_tcp"/><origin xyz="0 0 0.1034" rpy="0 0 0"/></joint>
</robot>
