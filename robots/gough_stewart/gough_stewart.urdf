<?xml version="1.0"?>
<robot name="gough_stewart">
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
    <origin xyz="0.21213203435596426 0.21213203435596423 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s2" />
  <joint name="platform_s2_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s2" />
    <origin xyz="0.07764571353075622 0.2897777478867205 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s3" />
  <joint name="platform_s3_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s3" />
    <origin xyz="-0.28977774788672045 0.0776457135307563 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s4" />
  <joint name="platform_s4_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s4" />
    <origin xyz="-0.2897777478867205 -0.07764571353075624 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s5" />
  <joint name="platform_s5_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s5" />
    <origin xyz="0.07764571353075608 -0.2897777478867205 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_s6" />
  <joint name="platform_s6_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_s6" />
    <origin xyz="0.2121320343559642 -0.2121320343559643 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_cross" />
  <joint name="leg1_u1" type="revolute">
    <parent link="base" />
    <child link="leg1_cross" />
    <origin xyz="0.48296291314453416 0.12940952255126037 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.25881904510252074 0.9659258262890683 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg1_u2" type="revolute">
    <parent link="leg1_cross" />
    <child link="leg1_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2960772397627394 0.17010673114093205 1.7810015119066218" />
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
    <origin xyz="-0.12940952255126043 0.48296291314453416 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.9659258262890683 -0.25881904510252085 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg2_u2" type="revolute">
    <parent link="leg2_cross" />
    <child link="leg2_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2960772397627394 -0.1701067311409321 -2.8281990631032197" />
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
    <origin xyz="-0.35355339059327373 0.3535533905932738 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.7071067811865476 -0.7071067811865475 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg3_u2" type="revolute">
    <parent link="leg3_cross" />
    <child link="leg3_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2960772397627394 0.17010673114093205 -2.407788692879769" />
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
    <origin xyz="-0.35355339059327384 -0.35355339059327373 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.7071067811865475 -0.7071067811865477 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg4_u2" type="revolute">
    <parent link="leg4_cross" />
    <child link="leg4_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.29607723976273936 -0.17010673114093208 -0.7338039607100243" />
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
    <origin xyz="-0.12940952255126031 -0.48296291314453416 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.9659258262890683 -0.25881904510252063 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg5_u2" type="revolute">
    <parent link="leg5_cross" />
    <child link="leg5_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.2960772397627393 0.1701067311409319 -0.31339359048657345" />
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
    <origin xyz="0.48296291314453416 -0.12940952255126034 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.2588190451025207 0.9659258262890683 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <joint name="leg6_u2" type="revolute">
    <parent link="leg6_cross" />
    <child link="leg6_lower" />
    <origin xyz="0.0 0.0 0.0" rpy="-0.29607723976273936 -0.17010673114093217 1.3605911416831715" />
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
</robot>
