<?xml version="1.0"?>
<robot name="ups8">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.02" rpy="0.0 0.0 0.0" />
      <mass value="20.0" />
      <inertia ixx="0.6151666666666665" ixy="0.0" ixz="0.0" iyy="0.6151666666666665" iyz="0.0" izz="1.2249999999999999" />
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
    <origin xyz="0.24574561328669753 0.1720729309053138 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s2" />
  <joint name="platform_s2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s2" />
    <origin xyz="0.17207293090531384 0.24574561328669753 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s3" />
  <joint name="platform_s3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s3" />
    <origin xyz="-0.17207293090531384 0.2457456132866975 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s4" />
  <joint name="platform_s4_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s4" />
    <origin xyz="-0.24574561328669756 0.17207293090531378 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s5" />
  <joint name="platform_s5_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s5" />
    <origin xyz="-0.24574561328669753 -0.17207293090531384 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s6" />
  <joint name="platform_s6_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s6" />
    <origin xyz="-0.17207293090531392 -0.24574561328669747 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s7" />
  <joint name="platform_s7_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s7" />
    <origin xyz="0.1720729309053138 -0.24574561328669753 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s8" />
  <joint name="platform_s8_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s8" />
    <origin xyz="0.24574561328669747 -0.17207293090531395 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_cross" />
  <joint name="leg1_u1" type="revolute">
    <parent link="base" />
    <child link="leg1_cross" />
    <origin xyz="0.492403876506104 0.08682408883346517 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.17364817766693033 0.984807753012208 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg1_u2" type="revolute">
    <parent link="leg1_cross" />
    <child link="leg1_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.28080595480500686 0.14540449784405593 1.7035625790928122" />
    <axis xyz="0.0 1.0 0.0" />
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
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg2_cross" />
  <joint name="leg2_u1" type="revolute">
    <parent link="base" />
    <child link="leg2_cross" />
    <origin xyz="0.08682408883346521 0.492403876506104 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.984807753012208 0.17364817766693041 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg2_u2" type="revolute">
    <parent link="leg2_cross" />
    <child link="leg2_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.28080595480500686 -0.14540449784405593 3.0088264012918775" />
    <axis xyz="0.0 1.0 0.0" />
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
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg3_cross" />
  <joint name="leg3_u1" type="revolute">
    <parent link="base" />
    <child link="leg3_cross" />
    <origin xyz="-0.08682408883346515 0.492403876506104 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.984807753012208 -0.1736481776669303 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg3_u2" type="revolute">
    <parent link="leg3_cross" />
    <child link="leg3_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2808059548050069 0.14540449784405599 -3.008826401291878" />
    <axis xyz="0.0 1.0 0.0" />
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
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg4_cross" />
  <joint name="leg4_u1" type="revolute">
    <parent link="base" />
    <child link="leg4_cross" />
    <origin xyz="-0.492403876506104 0.08682408883346514 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.17364817766693028 -0.984807753012208 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg4_u2" type="revolute">
    <parent link="leg4_cross" />
    <child link="leg4_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.28080595480500686 -0.1454044978440559 -1.7035625790928122" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg4_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg4_p" type="prismatic">
    <parent link="leg4_lower" />
    <child link="leg4_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg4_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg5_cross" />
  <joint name="leg5_u1" type="revolute">
    <parent link="base" />
    <child link="leg5_cross" />
    <origin xyz="-0.492403876506104 -0.08682408883346523 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.17364817766693047 -0.984807753012208 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg5_u2" type="revolute">
    <parent link="leg5_cross" />
    <child link="leg5_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.28080595480500686 0.14540449784405593 -1.438030074496981" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg5_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg5_p" type="prismatic">
    <parent link="leg5_lower" />
    <child link="leg5_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg5_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg6_cross" />
  <joint name="leg6_u1" type="revolute">
    <parent link="base" />
    <child link="leg6_cross" />
    <origin xyz="-0.08682408883346517 -0.492403876506104 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.984807753012208 -0.17364817766693033 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg6_u2" type="revolute">
    <parent link="leg6_cross" />
    <child link="leg6_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2808059548050069 -0.14540449784405607 -0.1327662522979155" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg6_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg6_p" type="prismatic">
    <parent link="leg6_lower" />
    <child link="leg6_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg6_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg7_cross" />
  <joint name="leg7_u1" type="revolute">
    <parent link="base" />
    <child link="leg7_cross" />
    <origin xyz="0.08682408883346499 -0.49240387650610407 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.9848077530122081 0.17364817766692997 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg7_u2" type="revolute">
    <parent link="leg7_cross" />
    <child link="leg7_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2808059548050069 0.14540449784405607 0.13276625229791514" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg7_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg7_p" type="prismatic">
    <parent link="leg7_lower" />
    <child link="leg7_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg7_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
  <link name="leg8_cross" />
  <joint name="leg8_u1" type="revolute">
    <parent link="base" />
    <child link="leg8_cross" />
    <origin xyz="0.492403876506104 -0.0868240888334652 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.1736481776669304 0.984807753012208 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg8_u2" type="revolute">
    <parent link="leg8_cross" />
    <child link="leg8_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2808059548050069 -0.1454044978440561 1.4380300744969812" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg8_lower">
    <inertial>
      <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0" />
      <mass value="3.0" />
      <inertia ixx="0.04067500000000001" ixy="0.0" ixz="0.0" iyy="0.04067500000000001" iyz="0.0" izz="0.00135" />
    </inertial>
  </link>
  <joint name="leg8_p" type="prismatic">
    <parent link="leg8_lower" />
    <child link="leg8_upper" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 0.0 1.0" />
    <limit lower="0.65" upper="1.05" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg8_upper">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.0 0.0 0.0" />
      <mass value="1.5" />
      <inertia ixx="0.0114" ixy="0.0" ixz="0.0" iyy="0.0114" iyz="0.0" izz="0.00030000000000000003" />
    </inertial>
  </link>
</robot>
