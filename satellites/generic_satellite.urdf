<?xml version="1.0"?>
<!-- The generic satellite of Figure 1 of the MAGI paper (Libersky, Allahdadi & Carney):
     a hollow ~1 m box bus with 2 mm Al 6061-T6 walls, a propellant tank, electronics, a battery, a
     reaction wheel, two solar-array wings on booms and an antenna on a mast.
     Engineering estimates for a ~100 kg smallsat: see satellites/README.md for every number.
     Link frames sit at the part centres; inertias are about the centre in link axes, from the
     shape formulas (tests/all/rigid.rs checks them). <limit effort> is the joint's break force
     in N; generic_satellite.toml gives wall thicknesses, the tank fill and boom thresholds. -->
<robot name="generic_satellite">
  <!-- bus (root link): hollow 1.0 m cube of 2 mm Al 6061-T6 walls (wall_thickness in generic_satellite.toml): 32.3064 kg -->
  <link name="bus">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="32.30642899"/>
      <inertia ixx="8.938207744" ixy="0" ixz="0" iyy="8.938207744" iyz="0" izz="8.938207744"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1.0 1.0 1.0"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1.0 1.0 1.0"/></geometry></collision>
  </link>
  <!-- propellant tank: 0.34 m sphere, 1.5 mm Al wall, full of water (hydrazine stand-in): 21.4991 kg -->
  <link name="tank">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="21.49907759"/>
      <inertia ixx="0.2554606082" ixy="0" ixz="0" iyy="0.2554606082" iyz="0" izz="0.2554606082"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.17"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.17"/></geometry></collision>
  </link>
  <!-- electronics box 1 (on-board computer, radios), homogenised: 4.0000 kg -->
  <link name="obc">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4"/>
      <inertia ixx="0.01666666667" ixy="0" ixz="0" iyy="0.02416666667" iyz="0" izz="0.03416666667"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.25 0.2 0.1"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.25 0.2 0.1"/></geometry></collision>
  </link>
  <!-- electronics box 2 (power conditioning and distribution), homogenised: 4.0000 kg -->
  <link name="pcdu">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4"/>
      <inertia ixx="0.01666666667" ixy="0" ixz="0" iyy="0.02416666667" iyz="0" izz="0.03416666667"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.25 0.2 0.1"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.25 0.2 0.1"/></geometry></collision>
  </link>
  <!-- Li-ion battery pack, homogenised: 6.0000 kg -->
  <link name="battery">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="6"/>
      <inertia ixx="0.01625" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.03125"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.2 0.15 0.1"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.2 0.15 0.1"/></geometry></collision>
  </link>
  <!-- reaction wheel (rotor + housing as one solid steel disc, not spinning): 3.0000 kg -->
  <link name="reaction_wheel">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3"/>
      <inertia ixx="0.0084" ixy="0" ixz="0" iyy="0.0084" iyz="0" izz="0.015"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="0.06"/></geometry><material name="steel_4340"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="0.06"/></geometry></collision>
  </link>
  <!-- solar-array boom: Al tube 50 mm x 2 mm, 0.4 m, along y: 0.3261 kg -->
  <link name="boom_py">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3260822378"/>
      <inertia ixx="0.004441837896" ixy="0" ixz="0" iyy="0.0001881494512" iyz="0" izz="0.004441837896"/></inertial>
    <visual><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.025" length="0.4"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.025" length="0.4"/></geometry></collision>
  </link>
  <!-- solar-array wing: 1.0 x 1.5 m honeycomb panel with cells, homogenised: 4.0000 kg -->
  <link name="wing_py">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4"/>
      <inertia ixx="0.7502083333" ixy="0" ixz="0" iyy="0.3335416667" iyz="0" izz="1.083333333"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1.0 1.5 0.025"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1.0 1.5 0.025"/></geometry></collision>
  </link>
  <!-- solar-array boom: Al tube 50 mm x 2 mm, 0.4 m, along y: 0.3261 kg -->
  <link name="boom_ny">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3260822378"/>
      <inertia ixx="0.004441837896" ixy="0" ixz="0" iyy="0.0001881494512" iyz="0" izz="0.004441837896"/></inertial>
    <visual><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.025" length="0.4"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.025" length="0.4"/></geometry></collision>
  </link>
  <!-- solar-array wing: 1.0 x 1.5 m honeycomb panel with cells, homogenised: 4.0000 kg -->
  <link name="wing_ny">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4"/>
      <inertia ixx="0.7502083333" ixy="0" ixz="0" iyy="0.3335416667" iyz="0" izz="1.083333333"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1.0 1.5 0.025"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1.0 1.5 0.025"/></geometry></collision>
  </link>
  <!-- antenna mast: Al tube 40 mm x 2 mm, 0.3 m, along z: 0.1936 kg -->
  <link name="mast">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1936113287"/>
      <inertia ixx="0.001487128616" ixy="0" ixz="0" iyy="0.001487128616" iyz="0" izz="7.008730099e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.02" length="0.3"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision>
  </link>
  <!-- antenna dish: 0.6 m reflector as a flat 10 mm disc, homogenised: 1.5000 kg -->
  <link name="dish">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/>
      <inertia ixx="0.0337625" ixy="0" ixz="0" iyy="0.0337625" iyz="0" izz="0.0675"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.3" length="0.01"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.3" length="0.01"/></geometry></collision>
  </link>
  <joint name="tank_mount" type="fixed"><parent link="bus"/><child link="tank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><limit effort="20000" velocity="0" lower="0" upper="0"/>
  </joint>
  <joint name="obc_mount" type="fixed"><parent link="bus"/><child link="obc"/>
    <origin xyz="0.3 0.3 -0.448" rpy="0 0 0"/><limit effort="10000" velocity="0" lower="0" upper="0"/>
  </joint>
  <joint name="pcdu_mount" type="fixed"><parent link="bus"/><child link="pcdu"/>
    <origin xyz="-0.3 0.3 -0.448" rpy="0 0 0"/><limit effort="10000" velocity="0" lower="0" upper="0"/>
  </joint>
  <joint name="battery_mount" type="fixed"><parent link="bus"/><child link="battery"/>
    <origin xyz="0.3 -0.3 -0.448" rpy="0 0 0"/><limit effort="10000" velocity="0" lower="0" upper="0"/>
  </joint>
  <joint name="reaction_wheel_mount" type="fixed"><parent link="bus"/><child link="reaction_wheel"/>
    <origin xyz="-0.3 -0.3 -0.468" rpy="0 0 0"/><limit effort="10000" velocity="0" lower="0" upper="0"/>
  </joint>
  <joint name="boom_py_mount" type="fixed"><parent link="bus"/><child link="boom_py"/>
    <origin xyz="0 0.7 0" rpy="0 0 0"/>
  </joint>
  <joint name="wing_py_mount" type="fixed"><parent link="boom_py"/><child link="wing_py"/>
    <origin xyz="0 0.95 0" rpy="0 0 0"/>
  </joint>
  <joint name="boom_ny_mount" type="fixed"><parent link="bus"/><child link="boom_ny"/>
    <origin xyz="0 -0.7 0" rpy="0 0 0"/>
  </joint>
  <joint name="wing_ny_mount" type="fixed"><parent link="boom_ny"/><child link="wing_ny"/>
    <origin xyz="0 -0.95 0" rpy="0 0 0"/>
  </joint>
  <joint name="mast_mount" type="fixed"><parent link="bus"/><child link="mast"/>
    <origin xyz="0 0 0.65" rpy="0 0 0"/><limit effort="3000" velocity="0" lower="0" upper="0"/>
  </joint>
  <joint name="dish_mount" type="fixed"><parent link="mast"/><child link="dish"/>
    <origin xyz="0 0 0.155" rpy="0 0 0"/><limit effort="2000" velocity="0" lower="0" upper="0"/>
  </joint>
</robot>
