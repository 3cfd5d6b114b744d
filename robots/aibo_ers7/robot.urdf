<?xml version="1.0"?>
<!-- Sony Aibo ERS-7 (shared/reference/aibo_ers7.md). Frame: x forward, y left, z up; the trunk
     link origin is the trunk centre at the height of the J1 (shoulder/hip pitch) axes.
     Kinematics: J1 axes at x = +-0.065 (front +), J2 axes at y = +-0.0625, knee 9 mm fore/aft
     (front forward, rear back), 4.7 mm outward and 69.5 mm below J2 (ref 1.1, 1.2).
     Joint axes and signs are Sony's (ref 3.1): J1 front (0,-1,0), rear (0,1,0), positive swings a
     front leg forward and a rear leg backward; J2 left (1,0,0), right (-1,0,0), positive moves the
     leg outward; J3 front (0,-1,0), rear (0,1,0), positive folds the lower leg. Limits are Sony's
     software ranges (ref 3.2): front J1 -115..130, rear J1 -130..115, J2 -10..88, J3 -25..122 deg.
     Legs: lf = left front, rf = right front, lh = left hind (rear), rh = right hind (rear).
     Paw: a 12 mm ball (ref 1.4: Tekkotsu 11.7-13 mm) placed so that at J3 = 30 deg its bottom is
     Sony's paw contact point (front 71.5 mm below / 28.3 mm ahead of the knee, rear 76.5 mm below /
     21.3 mm behind); its centre then lands within 1.3 mm of the Webots paw sensor points (ref 1.2).
     Masses and centres of mass are the Webots model's (ref 2.1; not ERS-7 measurements): trunk 0.613,
     J1 link 0.05, J2 link 0.073, J3 link 0.073 (here 0.068 shank + 0.005 paw ball, shank CoM moved
     to 38 mm so the pair keeps the 40 mm CoM), head group 0.225 lumped as a fixed link at
     (0.127, 0, 0.093) (stand neck pose), tail 0.006 as a fixed link at (-0.102, 0, 0.033).
     Total 1.628 kg.
     INERTIAS ARE ESTIMATES (no source gives any): solid primitives of the link mass, from ref 2.2
     (trunk box 0.232 x 0.100 x 0.115, J1 cylinder r 0.032 h 0.01, upper-leg box, lower-leg box
     along the shank, head box 0.10 x 0.07 x 0.07), paw ball and tail as a solid sphere/box.
     Collision: trunk box 0.232 x 0.100 x 0.115 (ref 1.3 mesh extent), J1 covers and upper-leg boxes
     from the Webots bounding objects, a 30 mm square shank box, the paw ball, a head box.
     Only box / cylinder / sphere. -->
<robot name="aibo_ers7">
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.613"/>
      <inertia ixx="1.190e-03" iyy="3.430e-03" izz="3.260e-03" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0045" rpy="0 0 0"/>
      <geometry><box size="0.232 0.1 0.115"/></geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.225"/>
      <inertia ixx="1.550e-04" iyy="2.360e-04" izz="2.360e-04" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.07 0.07"/></geometry>
    </collision>
  </link>
  <joint name="head_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="head"/>
    <origin xyz="0.127 0 0.093"/>
  </joint>
  <link name="tail">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.006"/>
      <inertia ixx="1.300e-06" iyy="1.300e-06" izz="1.300e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="tail_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="tail"/>
    <origin xyz="-0.102 0 0.033"/>
  </joint>

  <!-- lf leg -->
  <link name="lf_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.320e-05" iyy="2.560e-05" izz="1.320e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.0135 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.032" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="lf_j1" type="revolute">
    <parent link="trunk"/>
    <child link="lf_shoulder"/>
    <origin xyz="0.065 0.0625 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.007128639793479" upper="2.2689280275926285" effort="1.5" velocity="4.865"/>
  </joint>
  <link name="lf_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.073"/>
      <inertia ixx="3.050e-05" iyy="3.230e-05" izz="1.140e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0.006 -0.021" rpy="0 0 0"/>
      <geometry><box size="0.033 0.028 0.065"/></geometry>
    </collision>
  </link>
  <joint name="lf_j2" type="revolute">
    <parent link="lf_shoulder"/>
    <child link="lf_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.17453292519943295" upper="1.53588974175501" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="lf_shin">
    <inertial>
      <origin xyz="-0.003023 0 -0.03788" rpy="0 0.079636 0"/>
      <mass value="0.068"/>
      <inertia ixx="4.170e-05" iyy="4.260e-05" izz="1.580e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.002143 0 -0.026858" rpy="0 0.079636 0"/>
      <geometry><box size="0.03 0.03 0.053887"/></geometry>
    </collision>
  </link>
  <joint name="lf_j3" type="revolute">
    <parent link="lf_thigh"/>
    <child link="lf_shin"/>
    <origin xyz="0.009 0.0047 -0.0695"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4363323129985824" upper="2.129301687433082" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="lf_paw">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.880e-07" iyy="2.880e-07" izz="2.880e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="lf_paw_fixed" type="fixed">
    <parent link="lf_shin"/>
    <child link="lf_paw"/>
    <origin xyz="-0.005241 0 -0.065679"/>
  </joint>

  <!-- rf leg -->
  <link name="rf_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.320e-05" iyy="2.560e-05" izz="1.320e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0135 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.032" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rf_j1" type="revolute">
    <parent link="trunk"/>
    <child link="rf_shoulder"/>
    <origin xyz="0.065 -0.0625 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.007128639793479" upper="2.2689280275926285" effort="1.5" velocity="4.865"/>
  </joint>
  <link name="rf_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.073"/>
      <inertia ixx="3.050e-05" iyy="3.230e-05" izz="1.140e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.006 -0.021" rpy="0 0 0"/>
      <geometry><box size="0.033 0.028 0.065"/></geometry>
    </collision>
  </link>
  <joint name="rf_j2" type="revolute">
    <parent link="rf_shoulder"/>
    <child link="rf_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.17453292519943295" upper="1.53588974175501" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="rf_shin">
    <inertial>
      <origin xyz="-0.003023 0 -0.03788" rpy="0 0.079636 0"/>
      <mass value="0.068"/>
      <inertia ixx="4.170e-05" iyy="4.260e-05" izz="1.580e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.002143 0 -0.026858" rpy="0 0.079636 0"/>
      <geometry><box size="0.03 0.03 0.053887"/></geometry>
    </collision>
  </link>
  <joint name="rf_j3" type="revolute">
    <parent link="rf_thigh"/>
    <child link="rf_shin"/>
    <origin xyz="0.009 -0.0047 -0.0695"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4363323129985824" upper="2.129301687433082" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="rf_paw">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.880e-07" iyy="2.880e-07" izz="2.880e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="rf_paw_fixed" type="fixed">
    <parent link="rf_shin"/>
    <child link="rf_paw"/>
    <origin xyz="-0.005241 0 -0.065679"/>
  </joint>

  <!-- lh leg -->
  <link name="lh_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.320e-05" iyy="2.560e-05" izz="1.320e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.0135 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.032" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="lh_j1" type="revolute">
    <parent link="trunk"/>
    <child link="lh_shoulder"/>
    <origin xyz="-0.065 0.0625 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2689280275926285" upper="2.007128639793479" effort="1.5" velocity="4.865"/>
  </joint>
  <link name="lh_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.073"/>
      <inertia ixx="3.050e-05" iyy="3.230e-05" izz="1.140e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0.006 -0.021" rpy="0 0 0"/>
      <geometry><box size="0.035 0.028 0.065"/></geometry>
    </collision>
  </link>
  <joint name="lh_j2" type="revolute">
    <parent link="lh_shoulder"/>
    <child link="lh_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.17453292519943295" upper="1.53588974175501" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="lh_shin">
    <inertial>
      <origin xyz="0.007722 0 -0.037207" rpy="0 -0.204642 0"/>
      <mass value="0.068"/>
      <inertia ixx="4.640e-05" iyy="4.730e-05" izz="1.580e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.005683 0 -0.02738" rpy="0 -0.204642 0"/>
      <geometry><box size="0.03 0.03 0.055926"/></geometry>
    </collision>
  </link>
  <joint name="lh_j3" type="revolute">
    <parent link="lh_thigh"/>
    <child link="lh_shin"/>
    <origin xyz="-0.009 0.0047 -0.0695"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4363323129985824" upper="2.129301687433082" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="lh_paw">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.880e-07" iyy="2.880e-07" izz="2.880e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="lh_paw_fixed" type="fixed">
    <parent link="lh_shin"/>
    <child link="lh_paw"/>
    <origin xyz="0.013804 0 -0.066509"/>
  </joint>

  <!-- rh leg -->
  <link name="rh_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.320e-05" iyy="2.560e-05" izz="1.320e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0135 0" rpy="1.570796 0 0"/>
      <geometry><cylinder radius="0.032" length="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rh_j1" type="revolute">
    <parent link="trunk"/>
    <child link="rh_shoulder"/>
    <origin xyz="-0.065 -0.0625 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2689280275926285" upper="2.007128639793479" effort="1.5" velocity="4.865"/>
  </joint>
  <link name="rh_thigh">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.073"/>
      <inertia ixx="3.050e-05" iyy="3.230e-05" izz="1.140e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.006 -0.021" rpy="0 0 0"/>
      <geometry><box size="0.035 0.028 0.065"/></geometry>
    </collision>
  </link>
  <joint name="rh_j2" type="revolute">
    <parent link="rh_shoulder"/>
    <child link="rh_thigh"/>
    <origin xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.17453292519943295" upper="1.53588974175501" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="rh_shin">
    <inertial>
      <origin xyz="0.007722 0 -0.037207" rpy="0 -0.204642 0"/>
      <mass value="0.068"/>
      <inertia ixx="4.640e-05" iyy="4.730e-05" izz="1.580e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.005683 0 -0.02738" rpy="0 -0.204642 0"/>
      <geometry><box size="0.03 0.03 0.055926"/></geometry>
    </collision>
  </link>
  <joint name="rh_j3" type="revolute">
    <parent link="rh_thigh"/>
    <child link="rh_shin"/>
    <origin xyz="-0.009 -0.0047 -0.0695"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4363323129985824" upper="2.129301687433082" effort="1.5" velocity="5.28"/>
  </joint>
  <link name="rh_paw">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="2.880e-07" iyy="2.880e-07" izz="2.880e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="rh_paw_fixed" type="fixed">
    <parent link="rh_shin"/>
    <child link="rh_paw"/>
    <origin xyz="0.013804 0 -0.066509"/>
  </joint>
</robot>
