<?xml version="1.0"?>
<robot name="rrr3_planar">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <mass value="2.0" />
      <inertia ixx="0.007266666666666667" ixy="0.0" ixz="0.0" iyy="0.007266666666666667" iyz="0.0" izz="0.0144" />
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
    <origin xyz="0.0 0.1 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_c2" />
  <joint name="platform_c2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_c2" />
    <origin xyz="-0.08660254037844387 -0.05000000000000002 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_c3" />
  <joint name="platform_c3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_c3" />
    <origin xyz="0.08660254037844384 -0.050000000000000044 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_proximal">
    <inertial>
      <origin xyz="0.0 0.0 0.125" rpy="0.0 0.0 0.0" />
      <mass value="1.0" />
      <inertia ixx="0.005308333333333334" ixy="0.0" ixz="0.0" iyy="0.005308333333333334" iyz="0.0" izz="0.0002" />
    </inertial>
  </link>
  <joint name="leg1_r1" type="revolute">
    <parent link="base" />
    <child link="leg1_proximal" />
    <origin xyz="0.0 0.4 0.05" rpy="1.5707963267948966 0.0 0.9272952180016121" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_distal">
    <inertial>
      <origin xyz="0.0 0.0 0.125" rpy="0.0 0.0 0.0" />
      <mass value="0.8" />
      <inertia ixx="0.004231466666666667" ixy="0.0" ixz="0.0" iyy="0.004231466666666667" iyz="0.0" izz="0.00012959999999999998" />
    </inertial>
  </link>
  <joint name="leg1_r2" type="revolute">
    <parent link="leg1_proximal" />
    <child link="leg1_distal" />
    <origin xyz="0.0 0.0 0.25" rpy="3.141592653589793 -1.2870022175865687 3.141592653589793" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_tip" />
  <joint name="leg1_r3" type="revolute">
    <parent link="leg1_distal" />
    <child link="leg1_tip" />
    <origin xyz="0.0 0.0 0.25" rpy="-1.5707963267948966 0.9272952180016123 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_proximal">
    <inertial>
      <origin xyz="0.0 0.0 0.12499999999999999" rpy="0.0 0.0 0.0" />
      <mass value="1.0" />
      <inertia ixx="0.0053083333333333324" ixy="0.0" ixz="0.0" iyy="0.0053083333333333324" iyz="0.0" izz="0.0002" />
    </inertial>
  </link>
  <joint name="leg2_r1" type="revolute">
    <parent link="base" />
    <child link="leg2_proximal" />
    <origin xyz="-0.34641016151377546 -0.20000000000000007 0.05" rpy="1.5707963267948966 0.0 3.021690320394808" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_distal">
    <inertial>
      <origin xyz="0.0 0.0 0.125" rpy="0.0 0.0 0.0" />
      <mass value="0.8" />
      <inertia ixx="0.004231466666666667" ixy="0.0" ixz="0.0" iyy="0.004231466666666667" iyz="0.0" izz="0.00012959999999999998" />
    </inertial>
  </link>
  <joint name="leg2_r2" type="revolute">
    <parent link="leg2_proximal" />
    <child link="leg2_distal" />
    <origin xyz="0.0 0.0 0.24999999999999997" rpy="3.141592653589793 -1.287002217586569 3.141592653589793" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_tip" />
  <joint name="leg2_r3" type="revolute">
    <parent link="leg2_distal" />
    <child link="leg2_tip" />
    <origin xyz="0.0 0.0 0.25" rpy="-1.5707963267948966 -1.1670998843915836 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_proximal">
    <inertial>
      <origin xyz="0.0 0.0 0.125" rpy="0.0 0.0 0.0" />
      <mass value="1.0" />
      <inertia ixx="0.005308333333333334" ixy="0.0" ixz="0.0" iyy="0.005308333333333334" iyz="0.0" izz="0.0002" />
    </inertial>
  </link>
  <joint name="leg3_r1" type="revolute">
    <parent link="base" />
    <child link="leg3_proximal" />
    <origin xyz="0.34641016151377535 -0.20000000000000018 0.05" rpy="1.5707963267948966 0.0 -1.1670998843915839" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_distal">
    <inertial>
      <origin xyz="0.0 0.0 0.12499999999999999" rpy="0.0 0.0 0.0" />
      <mass value="0.8" />
      <inertia ixx="0.004231466666666666" ixy="0.0" ixz="0.0" iyy="0.004231466666666666" iyz="0.0" izz="0.00012959999999999998" />
    </inertial>
  </link>
  <joint name="leg3_r2" type="revolute">
    <parent link="leg3_proximal" />
    <child link="leg3_distal" />
    <origin xyz="0.0 0.0 0.25" rpy="3.141592653589793 -1.2870022175865687 3.141592653589793" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_tip" />
  <joint name="leg3_r3" type="revolute">
    <parent link="leg3_distal" />
    <child link="leg3_tip" />
    <origin xyz="0.0 0.0 0.25" rpy="1.5707963267948966 0.119902333194985 3.141592653589793" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
</robot>
