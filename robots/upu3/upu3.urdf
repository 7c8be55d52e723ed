<?xml version="1.0"?>
<robot name="upu3">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0" />
      <mass value="8.0" />
      <inertia ixx="0.08060000000000002" ixy="0.0" ixz="0.0" iyy="0.08060000000000002" iyz="0.0" izz="0.16000000000000003" />
    </inertial>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base" />
    <child link="platform" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_u1" />
  <joint name="platform_u1_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_u1" />
    <origin xyz="0.0 0.15 0.0" rpy="-0.4266274931268761 0.0 3.141592653589793" />
  </joint>
  <link name="platform_u2" />
  <joint name="platform_u2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_u2" />
    <origin xyz="-0.12990381056766578 -0.07500000000000001 0.0" rpy="-0.4266274931268761 0.0 -1.0471975511965976" />
  </joint>
  <link name="platform_u3" />
  <joint name="platform_u3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_u3" />
    <origin xyz="0.12990381056766576 -0.07500000000000007 0.0" rpy="-0.42662749312687603 0.0 1.0471975511965972" />
  </joint>
  <link name="leg1_cross" />
  <joint name="leg1_u1" type="revolute">
    <parent link="base" />
    <child link="leg1_cross" />
    <origin xyz="0.0 0.4 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg1_u2" type="revolute">
    <parent link="leg1_cross" />
    <child link="leg1_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.4266274931268761 0.0 3.141592653589793" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="2.5" />
      <inertia ixx="0.03389583333333334" ixy="0.0" ixz="0.0" iyy="0.03389583333333334" iyz="0.0" izz="0.001125" />
    </inertial>
  </link>
  <joint name="leg1_p" type="prismatic">
    <parent link="leg1_lower" />
    <child link="leg1_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.45" upper="0.85" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.2" />
      <inertia ixx="0.00912" ixy="0.0" ixz="0.0" iyy="0.00912" iyz="0.0" izz="0.00024" />
    </inertial>
  </link>
  <link name="leg1_cross2" />
  <joint name="leg1_u3" type="revolute">
    <parent link="leg1_upper" />
    <child link="leg1_cross2" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_tip" />
  <joint name="leg1_u4" type="revolute">
    <parent link="leg1_cross2" />
    <child link="leg1_tip" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_cross" />
  <joint name="leg2_u1" type="revolute">
    <parent link="base" />
    <child link="leg2_cross" />
    <origin xyz="-0.34641016151377546 -0.20000000000000007 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.5000000000000001 -0.8660254037844386 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg2_u2" type="revolute">
    <parent link="leg2_cross" />
    <child link="leg2_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.4266274931268761 0.0 -1.0471975511965976" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="2.5" />
      <inertia ixx="0.03389583333333334" ixy="0.0" ixz="0.0" iyy="0.03389583333333334" iyz="0.0" izz="0.001125" />
    </inertial>
  </link>
  <joint name="leg2_p" type="prismatic">
    <parent link="leg2_lower" />
    <child link="leg2_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.45" upper="0.85" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.2" />
      <inertia ixx="0.00912" ixy="0.0" ixz="0.0" iyy="0.00912" iyz="0.0" izz="0.00024" />
    </inertial>
  </link>
  <link name="leg2_cross2" />
  <joint name="leg2_u3" type="revolute">
    <parent link="leg2_upper" />
    <child link="leg2_cross2" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_tip" />
  <joint name="leg2_u4" type="revolute">
    <parent link="leg2_cross2" />
    <child link="leg2_tip" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_cross" />
  <joint name="leg3_u1" type="revolute">
    <parent link="base" />
    <child link="leg3_cross" />
    <origin xyz="0.34641016151377535 -0.20000000000000018 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.5000000000000004 0.8660254037844384 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg3_u2" type="revolute">
    <parent link="leg3_cross" />
    <child link="leg3_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.42662749312687603 0.0 1.0471975511965972" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="2.5" />
      <inertia ixx="0.03389583333333334" ixy="0.0" ixz="0.0" iyy="0.03389583333333334" iyz="0.0" izz="0.001125" />
    </inertial>
  </link>
  <joint name="leg3_p" type="prismatic">
    <parent link="leg3_lower" />
    <child link="leg3_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.45" upper="0.85" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.2" />
      <inertia ixx="0.00912" ixy="0.0" ixz="0.0" iyy="0.00912" iyz="0.0" izz="0.00024" />
    </inertial>
  </link>
  <link name="leg3_cross2" />
  <joint name="leg3_u3" type="revolute">
    <parent link="leg3_upper" />
    <child link="leg3_cross2" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_tip" />
  <joint name="leg3_u4" type="revolute">
    <parent link="leg3_cross2" />
    <child link="leg3_tip" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
</robot>
