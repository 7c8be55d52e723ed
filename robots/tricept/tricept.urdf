<?xml version="1.0"?>
<robot name="tricept">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <mass value="4.19" />
      <inertia ixx="0.01730190666666667" ixy="0.0" ixz="0.0" iyy="0.01730190666666667" iyz="0.0" izz="0.034324480000000004" />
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
    <origin xyz="0.0 0.128 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s2" />
  <joint name="platform_s2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s2" />
    <origin xyz="-0.11085125168440814 -0.06400000000000002 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s3" />
  <joint name="platform_s3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s3" />
    <origin xyz="0.11085125168440811 -0.06400000000000006 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_cross" />
  <joint name="leg1_u1" type="revolute">
    <parent link="base" />
    <child link="leg1_cross" />
    <origin xyz="0.0 0.37 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg1_u2" type="revolute">
    <parent link="leg1_cross" />
    <child link="leg1_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.26606146405698744 0.0 3.141592653589793" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.305" rpy="0.0 0.0 0.0" />
      <mass value="4.91" />
      <inertia ixx="0.15335566666666664" ixy="0.0" ixz="0.0" iyy="0.15335566666666664" iyz="0.0" izz="0.0022095" />
    </inertial>
  </link>
  <joint name="leg1_p" type="prismatic">
    <parent link="leg1_lower" />
    <child link="leg1_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.61" upper="0.99" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.19" rpy="0.0 0.0 0.0" />
      <mass value="1.08" />
      <inertia ixx="0.01307403" ixy="0.0" ixz="0.0" iyy="0.01307403" iyz="0.0" izz="0.00015606000000000002" />
    </inertial>
  </link>
  <link name="leg2_cross" />
  <joint name="leg2_u1" type="revolute">
    <parent link="base" />
    <child link="leg2_cross" />
    <origin xyz="-0.3204293994002423 -0.18500000000000003 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.5000000000000001 -0.8660254037844386 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg2_u2" type="revolute">
    <parent link="leg2_cross" />
    <child link="leg2_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2660614640569874 0.0 -1.0471975511965976" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.305" rpy="0.0 0.0 0.0" />
      <mass value="4.91" />
      <inertia ixx="0.15335566666666664" ixy="0.0" ixz="0.0" iyy="0.15335566666666664" iyz="0.0" izz="0.0022095" />
    </inertial>
  </link>
  <joint name="leg2_p" type="prismatic">
    <parent link="leg2_lower" />
    <child link="leg2_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.61" upper="0.99" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.19" rpy="0.0 0.0 0.0" />
      <mass value="1.08" />
      <inertia ixx="0.01307403" ixy="0.0" ixz="0.0" iyy="0.01307403" iyz="0.0" izz="0.00015606000000000002" />
    </inertial>
  </link>
  <link name="leg3_cross" />
  <joint name="leg3_u1" type="revolute">
    <parent link="base" />
    <child link="leg3_cross" />
    <origin xyz="0.3204293994002422 -0.18500000000000016 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.5000000000000004 0.8660254037844384 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg3_u2" type="revolute">
    <parent link="leg3_cross" />
    <child link="leg3_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2660614640569874 0.0 1.0471975511965972" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.305" rpy="0.0 0.0 0.0" />
      <mass value="4.91" />
      <inertia ixx="0.15335566666666664" ixy="0.0" ixz="0.0" iyy="0.15335566666666664" iyz="0.0" izz="0.0022095" />
    </inertial>
  </link>
  <joint name="leg3_p" type="prismatic">
    <parent link="leg3_lower" />
    <child link="leg3_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.61" upper="0.99" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.19" rpy="0.0 0.0 0.0" />
      <mass value="1.08" />
      <inertia ixx="0.01307403" ixy="0.0" ixz="0.0" iyy="0.01307403" iyz="0.0" izz="0.00015606000000000002" />
    </inertial>
  </link>
  <link name="leg4_guide">
    <inertial>
      <origin xyz="0.0 0.0 0.25" rpy="0.0 0.0 0.0" />
      <mass value="8.8" />
      <inertia ixx="0.18602833333333335" ixy="0.0" ixz="0.0" iyy="0.18602833333333335" iyz="0.0" izz="0.0053900000000000016" />
    </inertial>
  </link>
  <joint name="leg4_guide_joint" type="fixed">
    <parent link="base" />
    <child link="leg4_guide" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg4_slider">
    <inertial>
      <origin xyz="0.0 0.0 -0.225" rpy="0.0 0.0 0.0" />
      <mass value="3.6" />
      <inertia ixx="0.061110000000000005" ixy="0.0" ixz="0.0" iyy="0.061110000000000005" iyz="0.0" izz="0.00072" />
    </inertial>
  </link>
  <joint name="leg4_p" type="prismatic">
    <parent link="leg4_guide" />
    <child link="leg4_slider" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.6" upper="1.2" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg4_cross" />
  <joint name="leg4_u1" type="revolute">
    <parent link="leg4_slider" />
    <child link="leg4_cross" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="1.0 0.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg4_tip" />
  <joint name="leg4_u2" type="revolute">
    <parent link="leg4_cross" />
    <child link="leg4_tip" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
</robot>
