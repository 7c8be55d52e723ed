<?xml version="1.0"?>
<robot name="rrr3_spherical">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <mass value="0.5" />
      <inertia ixx="0.00048750000000000003" ixy="0.0" ixz="0.0" iyy="0.00048750000000000003" iyz="0.0" izz="0.0009" />
    </inertial>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base" />
    <child link="platform" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_c1" />
  <joint name="platform_c1_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_c1" />
    <origin xyz="-0.05656854249492379 0.03265986323710907 0.04618802153517004" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_c2" />
  <joint name="platform_c2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_c2" />
    <origin xyz="0.0 -0.06531972647421809 0.04618802153517004" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_c3" />
  <joint name="platform_c3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_c3" />
    <origin xyz="0.056568542494923796 0.03265986323710905 0.04618802153517004" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_proximal">
    <inertial>
      <origin xyz="0.0 0.0 0.09219544457292889" rpy="0.0 0.0 0.0" />
      <mass value="0.25" />
      <inertia ixx="0.0007145833333333336" ixy="0.0" ixz="0.0" iyy="0.0007145833333333336" iyz="0.0" izz="1.25e-05" />
    </inertial>
  </link>
  <joint name="leg1_r1" type="revolute">
    <parent link="base" />
    <child link="leg1_proximal" />
    <origin xyz="0.0 0.09797958971132711 0.2307179676972449" rpy="-0.07677189126977797 0.6154797086703871 -0.5235987755982987" />
    <axis xyz="0.0 0.7592566023652967 -0.6507913734559685" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_distal">
    <inertial>
      <origin xyz="0.0 0.0 0.08062257748298549" rpy="0.0 0.0 0.0" />
      <mass value="0.2" />
      <inertia ixx="0.00043653333333333323" ixy="0.0" ixz="0.0" iyy="0.00043653333333333323" iyz="0.0" izz="6.4e-06" />
    </inertial>
  </link>
  <joint name="leg1_r2" type="revolute">
    <parent link="leg1_proximal" />
    <child link="leg1_distal" />
    <origin xyz="0.0 0.0 0.18439088914585777" rpy="-2.622446539343271 0.7086262721276703 1.570796326794896" />
    <axis xyz="0.0 0.49613893835683376 0.8682431421244593" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_tip" />
  <joint name="leg1_r3" type="revolute">
    <parent link="leg1_distal" />
    <child link="leg1_tip" />
    <origin xyz="0.0 0.0 0.16124515496597097" rpy="-2.526112944919407 1.304544277643971 1.570796326794895" />
    <axis xyz="0.7071067811865474 -0.4082482904638634 -0.5773502691896258" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_proximal">
    <inertial>
      <origin xyz="0.0 0.0 0.0921954445729289" rpy="0.0 0.0 0.0" />
      <mass value="0.25" />
      <inertia ixx="0.0007145833333333339" ixy="0.0" ixz="0.0" iyy="0.0007145833333333339" iyz="0.0" izz="1.25e-05" />
    </inertial>
  </link>
  <joint name="leg2_r1" type="revolute">
    <parent link="base" />
    <child link="leg2_proximal" />
    <origin xyz="-0.0848528137423857 -0.04898979485566357 0.2307179676972449" rpy="-0.0767718912697778 0.6154797086703875 1.5707963267948963" />
    <axis xyz="0.0 0.7592566023652962 -0.6507913734559688" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_distal">
    <inertial>
      <origin xyz="0.0 0.0 0.08062257748298553" rpy="0.0 0.0 0.0" />
      <mass value="0.2" />
      <inertia ixx="0.00043653333333333366" ixy="0.0" ixz="0.0" iyy="0.00043653333333333366" iyz="0.0" izz="6.4e-06" />
    </inertial>
  </link>
  <joint name="leg2_r2" type="revolute">
    <parent link="leg2_proximal" />
    <child link="leg2_distal" />
    <origin xyz="0.0 0.0 0.18439088914585786" rpy="-2.6224465393432705 0.7086262721276702 1.5707963267948963" />
    <axis xyz="0.0 0.49613893835683376 0.8682431421244594" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_tip" />
  <joint name="leg2_r3" type="revolute">
    <parent link="leg2_distal" />
    <child link="leg2_tip" />
    <origin xyz="0.0 0.0 0.16124515496597103" rpy="-1.8464391260111623 -0.6610431688506865 2.6810386619084707" />
    <axis xyz="0.0 0.816496580927726 -0.5773502691896258" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_proximal">
    <inertial>
      <origin xyz="0.0 0.0 0.09219544457292889" rpy="0.0 0.0 0.0" />
      <mass value="0.25" />
      <inertia ixx="0.0007145833333333336" ixy="0.0" ixz="0.0" iyy="0.0007145833333333336" iyz="0.0" izz="1.25e-05" />
    </inertial>
  </link>
  <joint name="leg3_r1" type="revolute">
    <parent link="base" />
    <child link="leg3_proximal" />
    <origin xyz="0.08485281374238568 -0.048989794855663606 0.2307179676972449" rpy="-0.07677189126977814 0.615479708670387 -2.617993877991495" />
    <axis xyz="0.0 0.7592566023652968 -0.6507913734559684" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_distal">
    <inertial>
      <origin xyz="0.0 0.0 0.08062257748298551" rpy="0.0 0.0 0.0" />
      <mass value="0.2" />
      <inertia ixx="0.0004365333333333336" ixy="0.0" ixz="0.0" iyy="0.0004365333333333336" iyz="0.0" izz="6.4e-06" />
    </inertial>
  </link>
  <joint name="leg3_r2" type="revolute">
    <parent link="leg3_proximal" />
    <child link="leg3_distal" />
    <origin xyz="0.0 0.0 0.18439088914585777" rpy="-2.6224465393432705 0.7086262721276702 1.570796326794897" />
    <axis xyz="0.0 0.4961389383568336 0.8682431421244594" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_tip" />
  <joint name="leg3_r3" type="revolute">
    <parent link="leg3_distal" />
    <child link="leg3_tip" />
    <origin xyz="0.0 0.0 0.16124515496597103" rpy="1.8022736907650754 -0.35845003963183114 -0.7149902680112784" />
    <axis xyz="-0.7071067811865475 -0.40824829046386313 -0.5773502691896258" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
</robot>
