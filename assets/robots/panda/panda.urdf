<?xml version="1.0"?>
<!-- Franka Emika Panda, written for mops from Franka's published kinematics (modified DH parameters,
     joint limits and maximum velocities; shared/reference/mops-reference.md §11). Joint i's origin is
     Rx(alpha) * Tx(a) * Tz(d) of row i, i.e. xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0).
     Collision geometry is ours, chosen to cover the links (the hand's housing is a capsule 21 cm long across the
     fingers whose underside is 4.8 cm above the tool centre, where the fingers leave it; the nearly closed fingers are
     one vertical capsule on the hand's axis, 1.5 cm in radius, ending 1 cm past the tool centre, so that a push's
     contact does not depend on the hand's turn about its axis): mops reads each collision <cylinder> as a capsule
     (the cylinder plus hemispherical caps), the usual shape for trajectory optimisation.
     The hand sits on the flange (0.107 m along joint 7's z) rotated -pi/4 about z; panda_tcp is the point
     between the fingertips, 0.1034 m along the flange z; its z axis points away from the wrist.
     Inertials (for the dynamic simulators): links 1-7 from Gaz et al.'s identification (RA-L 2019), base,
     hand and fingers from franka_description, each about its centre of mass in the link frame
     (shared/reference/panda-dynamics.md §1.2); efforts are Franka's torque limits (87 / 12 N m). -->
<robot name="panda">
  <link name="panda_link0">
    <inertial><origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/><mass value="0.629769"/><inertia ixx="0.00315" iyy="0.00388" izz="0.004285" ixy="8.2904e-07" ixz="0.00015" iyz="8.2299e-06"/></inertial>
    <collision><origin xyz="-0.04 0 0.095" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.09"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <inertial><origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/><mass value="4.970684"/><inertia ixx="0.70337" iyy="0.70661" izz="0.009117" ixy="-0.000139" ixz="0.006772" iyz="0.019169"/></inertial>
    <collision><origin xyz="0 0 -0.105" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.17"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <inertial><origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/><mass value="0.646926"/><inertia ixx="0.007962" iyy="0.02811" izz="0.025995" ixy="-0.003925" ixz="0.010254" iyz="0.000704"/></inertial>
    <collision><origin xyz="0 -0.095 -0.02" rpy="0 1.3633 -1.5708"/><geometry><cylinder radius="0.075" length="0.194165"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <inertial><origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/><mass value="3.228604"/><inertia ixx="0.037242" iyy="0.036155" izz="0.01083" ixy="-0.004761" ixz="-0.011396" iyz="-0.012805"/></inertial>
    <collision><origin xyz="0 0 -0.085" rpy="0 0 0"/><geometry><cylinder radius="0.07" length="0.15"/></geometry></collision>
    <collision><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.04"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <inertial><origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/><mass value="3.587895"/><inertia ixx="0.025853" iyy="0.019552" izz="0.028323" ixy="0.007796" ixz="-0.001332" iyz="0.008641"/></inertial>
    <collision><origin xyz="-0.04125 0.06 0" rpy="0 1.5708 2.17308"/><geometry><cylinder radius="0.07" length="0.145624"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <inertial><origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/><mass value="1.225946"/><inertia ixx="0.035549" iyy="0.029474" izz="0.008627" ixy="-0.002117" ixz="-0.004037" iyz="0.000229"/></inertial>
    <collision><origin xyz="0 0.065 -0.16" rpy="0 0.14889 1.5708"/><geometry><cylinder radius="0.06" length="0.202237"/></geometry></collision>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.08"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <inertial><origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/><mass value="1.666555"/><inertia ixx="0.001964" iyy="0.004354" izz="0.005433" ixy="0.000109" ixz="-0.001158" iyz="0.000341"/></inertial>
    <collision><origin xyz="0.044 0 -0.01" rpy="0 1.34732 0"/><geometry><cylinder radius="0.06" length="0.0902441"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <inertial><origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/><mass value="0.735522"/><inertia ixx="0.012516" iyy="0.010027" izz="0.004815" ixy="-0.000428" ixz="-0.001196" iyz="-0.000741"/></inertial>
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
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963268 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <link name="panda_link8">
  </link>
  <joint name="panda_joint8" type="fixed"><parent link="panda_link7"/><child link="panda_link8"/><origin xyz="0 0 0.107" rpy="0 0 0"/></joint>
  <link name="panda_hand">
    <inertial><origin xyz="-0.01 0 0.03" rpy="0 0 0"/><mass value="0.73"/><inertia ixx="0.001" iyy="0.0025" izz="0.0017" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.035" rpy="0 1.5708 1.5708"/><geometry><cylinder radius="0.025" length="0.16"/></geometry></collision>
    <collision><origin xyz="0 0 0.0834" rpy="0 0 0"/><geometry><cylinder radius="0.015" length="0.03"/></geometry></collision>
  </link>
  <joint name="panda_hand_joint" type="fixed"><parent link="panda_link8"/><child link="panda_hand"/><origin xyz="0 0 0" rpy="0 0 -0.7853981634"/></joint>
  <link name="panda_leftfinger">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.015"/><inertia ixx="2.375e-06" iyy="2.375e-06" izz="7.5e-07" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="panda_rightfinger">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.015"/><inertia ixx="2.375e-06" iyy="2.375e-06" izz="7.5e-07" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="panda_finger_joint1" type="prismatic"><parent link="panda_hand"/><child link="panda_leftfinger"/><origin xyz="0 0 0.0584" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="0.2" effort="20"/></joint>
  <joint name="panda_finger_joint2" type="prismatic"><parent link="panda_hand"/><child link="panda_rightfinger"/><origin xyz="0 0 0.0584" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" velocity="0.2" effort="20"/><mimic joint="panda_finger_joint1"/></joint>
  <link name="panda_tcp">
  </link>
  <joint name="panda_tcp_joint" type="fixed"><parent link="panda_hand"/><child link="panda_tcp"/><origin xyz="0 0 0.1034" rpy="0 0 0"/></joint>
</robot>
