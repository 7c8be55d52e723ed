<?xml version="1.0"?>
<robot name="delta">
  <link name="base" />
  <link name="platform">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <mass value="0.6" />
      <inertia ixx="0.001" ixy="0.0" ixz="0.0" iyy="0.001" iyz="0.0" izz="0.002" />
    </inertial>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base" />
    <child link="platform" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_arm">
    <inertial>
      <origin xyz="0.22511177558816925 0.0 -0.10874138352780756" rpy="0.0 0.0 0.0" />
      <mass value="0.35" />
      <inertia ixx="0.0012" ixy="0.0" ixz="0.0" iyy="0.002" iyz="0.0" izz="0.0012" />
    </inertial>
  </link>
  <joint name="leg1_r" type="revolute">
    <parent link="base" />
    <child link="leg1_arm" />
    <origin xyz="0.2 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_elbow" />
  <joint name="leg1_elbow_joint" type="fixed">
    <parent link="leg1_arm" />
    <child link="leg1_elbow" />
    <origin xyz="0.22511177558816925 0.0 -0.10874138352780756" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_a_cross" />
  <joint name="leg1_a_u1" type="revolute">
    <parent link="leg1_arm" />
    <child link="leg1_a_cross" />
    <origin xyz="0.22511177558816925 0.03 -0.10874138352780756" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_rod_a" />
  <joint name="leg1_a_u2" type="revolute">
    <parent link="leg1_a_cross" />
    <child link="leg1_rod_a" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.7313322063761074 0.0 0.6820214101603077" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_a_s" />
  <joint name="leg1_a_s_joint" type="fixed">
    <parent link="leg1_rod_a" />
    <child link="leg1_a_s" />
    <origin xyz="-0.37511177558816927 0.0 -0.40223271350685913" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_leg1_a" />
  <joint name="platform_leg1_a_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_leg1_a" />
    <origin xyz="0.05 0.03 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg1_b_cross" />
  <joint name="leg1_b_u1" type="revolute">
    <parent link="leg1_arm" />
    <child link="leg1_b_cross" />
    <origin xyz="0.22511177558816925 -0.03 -0.10874138352780756" rpy="0.0 0.0 0.0" />
    <axis xyz="0.0 1.0 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_rod_b" />
  <joint name="leg1_b_u2" type="revolute">
    <parent link="leg1_b_cross" />
    <child link="leg1_rod_b" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.7313322063761074 0.0 0.6820214101603077" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg1_b_s" />
  <joint name="leg1_b_s_joint" type="fixed">
    <parent link="leg1_rod_b" />
    <child link="leg1_b_s" />
    <origin xyz="-0.37511177558816927 0.0 -0.40223271350685913" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_leg1_b" />
  <joint name="platform_leg1_b_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_leg1_b" />
    <origin xyz="0.05 -0.03 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg2_arm">
    <inertial>
      <origin xyz="-0.11255588779408456 0.19495251635037616 -0.10874138352780756" rpy="0.0 0.0 0.0" />
      <mass value="0.35" />
      <inertia ixx="0.0018000000000000002" ixy="0.00034641016151377535" ixz="0.0" iyy="0.0014" iyz="0.0" izz="0.0012" />
    </inertial>
  </link>
  <joint name="leg2_r" type="revolute">
    <parent link="base" />
    <child link="leg2_arm" />
    <origin xyz="-0.09999999999999996 0.17320508075688776 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.8660254037844387 -0.4999999999999998 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_elbow" />
  <joint name="leg2_elbow_joint" type="fixed">
    <parent link="leg2_arm" />
    <child link="leg2_elbow" />
    <origin xyz="-0.11255588779408456 0.19495251635037616 -0.10874138352780756" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg2_a_cross" />
  <joint name="leg2_a_u1" type="revolute">
    <parent link="leg2_arm" />
    <child link="leg2_a_cross" />
    <origin xyz="-0.13853664990761771 0.17995251635037615 -0.10874138352780756" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.8660254037844387 -0.4999999999999998 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_rod_a" />
  <joint name="leg2_a_u2" type="revolute">
    <parent link="leg2_a_cross" />
    <child link="leg2_rod_a" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.3656661031880536 -0.6333522693274329 0.6820214101603076" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_a_s" />
  <joint name="leg2_a_s_joint" type="fixed">
    <parent link="leg2_rod_a" />
    <child link="leg2_a_s" />
    <origin xyz="0.18755588779408455 -0.32485632691804195 -0.40223271350685913" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_leg2_a" />
  <joint name="platform_leg2_a_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_leg2_a" />
    <origin xyz="-0.050980762113533154 0.028301270189221947 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg2_b_cross" />
  <joint name="leg2_b_u1" type="revolute">
    <parent link="leg2_arm" />
    <child link="leg2_b_cross" />
    <origin xyz="-0.08657512568055138 0.20995251635037618 -0.10874138352780756" rpy="0.0 0.0 0.0" />
    <axis xyz="-0.8660254037844387 -0.4999999999999998 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_rod_b" />
  <joint name="leg2_b_u2" type="revolute">
    <parent link="leg2_b_cross" />
    <child link="leg2_rod_b" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.3656661031880536 -0.6333522693274329 0.6820214101603076" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg2_b_s" />
  <joint name="leg2_b_s_joint" type="fixed">
    <parent link="leg2_rod_b" />
    <child link="leg2_b_s" />
    <origin xyz="0.18755588779408452 -0.324856326918042 -0.40223271350685913" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_leg2_b" />
  <joint name="platform_leg2_b_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_leg2_b" />
    <origin xyz="0.0009807621135331686 0.05830127018922193 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg3_arm">
    <inertial>
      <origin xyz="-0.11255588779408471 -0.19495251635037614 -0.10874138352780756" rpy="0.0 0.0 0.0" />
      <mass value="0.35" />
      <inertia ixx="0.0017999999999999997" ixy="-0.0003464101615137757" ixz="0.0" iyy="0.0014000000000000004" iyz="0.0" izz="0.0012" />
    </inertial>
  </link>
  <joint name="leg3_r" type="revolute">
    <parent link="base" />
    <child link="leg3_arm" />
    <origin xyz="-0.10000000000000009 -0.17320508075688767 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.8660254037844384 -0.5000000000000004 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_elbow" />
  <joint name="leg3_elbow_joint" type="fixed">
    <parent link="leg3_arm" />
    <child link="leg3_elbow" />
    <origin xyz="-0.11255588779408471 -0.19495251635037614 -0.10874138352780756" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg3_a_cross" />
  <joint name="leg3_a_u1" type="revolute">
    <parent link="leg3_arm" />
    <child link="leg3_a_cross" />
    <origin xyz="-0.08657512568055156 -0.20995251635037615 -0.10874138352780756" rpy="0.0 0.0 0.0" />
    <axis xyz="0.8660254037844384 -0.5000000000000004 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_rod_a" />
  <joint name="leg3_a_u2" type="revolute">
    <parent link="leg3_a_cross" />
    <child link="leg3_rod_a" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.36566610318805404 0.6333522693274326 0.6820214101603077" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_a_s" />
  <joint name="leg3_a_s_joint" type="fixed">
    <parent link="leg3_rod_a" />
    <child link="leg3_a_s" />
    <origin xyz="0.18755588779408477 0.3248563269180419 -0.40223271350685913" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_leg3_a" />
  <joint name="platform_leg3_a_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_leg3_a" />
    <origin xyz="0.000980762113533127 -0.05830127018922193 0.0" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="leg3_b_cross" />
  <joint name="leg3_b_u1" type="revolute">
    <parent link="leg3_arm" />
    <child link="leg3_b_cross" />
    <origin xyz="-0.13853664990761785 -0.17995251635037612 -0.10874138352780756" rpy="0.0 0.0 0.0" />
    <axis xyz="0.8660254037844384 -0.5000000000000004 0.0" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_rod_b" />
  <joint name="leg3_b_u2" type="revolute">
    <parent link="leg3_b_cross" />
    <child link="leg3_rod_b" />
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
    <axis xyz="0.36566610318805404 0.6333522693274326 0.6820214101603077" />
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="10000.0" velocity="1.0" />
  </joint>
  <link name="leg3_b_s" />
  <joint name="leg3_b_s_joint" type="fixed">
    <parent link="leg3_rod_b" />
    <child link="leg3_b_s" />
    <origin xyz="0.18755588779408477 0.3248563269180419 -0.40223271350685913" rpy="0.0 0.0 0.0" />
  </joint>
  <link name="platform_leg3_b" />
  <joint name="platform_leg3_b_joint" type="fixed">
    <parent link="platform" />
    <child link="platform_leg3_b" />
    <origin xyz="-0.05098076211353317 -0.028301270189221905 0.0" rpy="0.0 0.0 0.0" />
  </joint>
</robot>
