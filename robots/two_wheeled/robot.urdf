<?xml version="1.0"?>
<!-- A Khepera-like differential-drive robot (shared/reference/simple_robot.md): a 55 mm body,
     two 10 mm wheels on one axle, two frictionless ball casters. The base frame sits on the
     axle, 10 mm above the ground; x points forward, z up. Inertias are those of the solid
     primitives (estimated, not measured). -->
<robot name="two_wheeled">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.008"/>
      <mass value="0.060"/>
      <!-- solid cylinder r = 0.0275 m, h = 0.03 m -->
      <inertia ixx="1.58e-05" iyy="1.58e-05" izz="2.27e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.008"/>
      <geometry><cylinder radius="0.0275" length="0.030"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <inertial>
      <mass value="0.003"/>
      <inertia ixx="7.9e-08" iyy="1.5e-07" izz="7.9e-08" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.010" length="0.004"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.0225 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <mass value="0.003"/>
      <inertia ixx="7.9e-08" iyy="1.5e-07" izz="7.9e-08" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.010" length="0.004"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.0225 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="front_caster">
    <inertial>
      <mass value="0.0005"/>
      <inertia ixx="1.8e-09" iyy="1.8e-09" izz="1.8e-09" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision><geometry><sphere radius="0.003"/></geometry></collision>
  </link>
  <joint name="front_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_caster"/>
    <origin xyz="0.018 0 -0.007"/>
  </joint>

  <link name="rear_caster">
    <inertial>
      <mass value="0.0005"/>
      <inertia ixx="1.8e-09" iyy="1.8e-09" izz="1.8e-09" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision><geometry><sphere radius="0.003"/></geometry></collision>
  </link>
  <joint name="rear_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_caster"/>
    <origin xyz="-0.018 0 -0.007"/>
  </joint>
</robot>
