<?xml version="1.0"?>
<robot name="a3_head">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.02" rpy="0.0 0.0 0.0" />
      <mass value="15.0" />
      <inertia ixx="0.236375" ixy="0.0" ixz="0.0" iyy="0.236375" iyz="0.0" izz="0.46875" />
    </inertial>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base" />
    <child link="platform" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s1" />
  <joint name="platform_s1_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s1" />
    <origin xyz="0.0 0.2 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s2" />
  <joint name="platform_s2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s2" />
    <origin xyz="-0.17320508075688773 -0.10000000000000003 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s3" />
  <joint name="platform_s3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s3" />
    <origin xyz="0.17320508075688767 -0.10000000000000009 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <joint name="leg1_r" type="revolute">
    <parent link="base" />
    <child link="leg1_lower" />
    <origin xyz="0.0 0.4 0.0" rpy="-0.2782996590051114 0.0 3.141592653589793" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg1_p" type="prismatic">
    <parent link="leg1_lower" />
    <child link="leg1_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.55" upper="0.95" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <joint name="leg2_r" type="revolute">
    <parent link="base" />
    <child link="leg2_lower" />
    <origin xyz="-0.34641016151377546 -0.20000000000000007 0.0" rpy="-0.2782996590051114 0.0 -1.0471975511965976" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg2_p" type="prismatic">
    <parent link="leg2_lower" />
    <child link="leg2_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.55" upper="0.95" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <joint name="leg3_r" type="revolute">
    <parent link="base" />
    <child link="leg3_lower" />
    <origin xyz="0.34641016151377535 -0.20000000000000018 0.0" rpy="-0.27829965900511133 0.0 1.0471975511965972" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg3_p" type="prismatic">
    <parent link="leg3_lower" />
    <child link="leg3_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.55" upper="0.95" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
</robot>
