<?xml version="1.0"?>
<!-- A 15 cm, 800 g microsatellite of the class broken up in the Kyushu University / NASA ODPO
     ground tests (Hanada & Liou, Adv. Space Res. 41 (2008) 1132-1137): an aluminium frame with six
     side panels, four circuit-board trays, a battery and a transmitter, each a link on a breakable
     fixed joint. The paper gives only the size and mass: every dimension, material and mass here is
     an engineering estimate (satellites/README.md, microsat section). Frame: cube centre at the
     origin, z up through the board stack. Link frames sit at the part centres; inertias are about
     the centre in link axes from the shape formulas, and every mass is its material density times
     its shape volume (tests/all/microsat.rs checks both). Break thresholds and the joints'
     response time are in microsat.toml. -->
<robot name="microsat">
  <!-- structure frame: 12 Al 6061-T6 bars 5 x 5 mm on the cube's edges (4 vertical 150 mm, 8 horizontal 140 mm): 0.116229 kg -->
  <link name="frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.116229"/>
      <inertia ixx="0.00094798715" ixy="0" ixz="0" iyy="0.00094798715" iyz="0" izz="0.00094798715"/></inertial>
    <visual><origin xyz="-0.0725 -0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="-0.0725 -0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></collision>
    <visual><origin xyz="-0.0725 0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></visual>
    <collision><origin xyz="-0.0725 0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></collision>
    <visual><origin xyz="0.0725 -0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></visual>
    <collision><origin xyz="0.0725 -0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></collision>
    <visual><origin xyz="0.0725 0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></visual>
    <collision><origin xyz="0.0725 0.0725 0" rpy="0 0 0"/><geometry><box size="0.005 0.005 0.15"/></geometry></collision>
    <visual><origin xyz="0 -0.0725 -0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></visual>
    <collision><origin xyz="0 -0.0725 -0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></collision>
    <visual><origin xyz="0 -0.0725 0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></visual>
    <collision><origin xyz="0 -0.0725 0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></collision>
    <visual><origin xyz="0 0.0725 -0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></visual>
    <collision><origin xyz="0 0.0725 -0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></collision>
    <visual><origin xyz="0 0.0725 0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></visual>
    <collision><origin xyz="0 0.0725 0.0725" rpy="0 0 0"/><geometry><box size="0.14 0.005 0.005"/></geometry></collision>
    <visual><origin xyz="-0.0725 0 -0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></visual>
    <collision><origin xyz="-0.0725 0 -0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></collision>
    <visual><origin xyz="-0.0725 0 0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></visual>
    <collision><origin xyz="-0.0725 0 0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></collision>
    <visual><origin xyz="0.0725 0 -0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></visual>
    <collision><origin xyz="0.0725 0 -0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></collision>
    <visual><origin xyz="0.0725 0 0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></visual>
    <collision><origin xyz="0.0725 0 0.0725" rpy="0 0 0"/><geometry><box size="0.005 0.14 0.005"/></geometry></collision>
  </link>
  <!-- side panel: Al 6061-T6 plate 140 x 140 x 1 mm filling the px face between the frame bars: 0.052979 kg -->
  <link name="panel_px">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0529788"/>
      <inertia ixx="0.00017306408" ixy="0" ixz="0" iyy="8.65364549e-05" iyz="0" izz="8.65364549e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.001 0.14 0.14"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.001 0.14 0.14"/></geometry></collision>
  </link>
  <!-- side panel: Al 6061-T6 plate 140 x 140 x 1 mm filling the nx face between the frame bars: 0.052979 kg -->
  <link name="panel_nx">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0529788"/>
      <inertia ixx="0.00017306408" ixy="0" ixz="0" iyy="8.65364549e-05" iyz="0" izz="8.65364549e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.001 0.14 0.14"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.001 0.14 0.14"/></geometry></collision>
  </link>
  <!-- side panel: Al 6061-T6 plate 140 x 140 x 1 mm filling the py face between the frame bars: 0.052979 kg -->
  <link name="panel_py">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0529788"/>
      <inertia ixx="8.65364549e-05" ixy="0" ixz="0" iyy="0.00017306408" iyz="0" izz="8.65364549e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.001 0.14"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.001 0.14"/></geometry></collision>
  </link>
  <!-- side panel: Al 6061-T6 plate 140 x 140 x 1 mm filling the ny face between the frame bars: 0.052979 kg -->
  <link name="panel_ny">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0529788"/>
      <inertia ixx="8.65364549e-05" ixy="0" ixz="0" iyy="0.00017306408" iyz="0" izz="8.65364549e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.001 0.14"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.001 0.14"/></geometry></collision>
  </link>
  <!-- side panel: Al 6061-T6 plate 140 x 140 x 1 mm filling the pz face between the frame bars: 0.052979 kg -->
  <link name="panel_pz">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0529788"/>
      <inertia ixx="8.65364549e-05" ixy="0" ixz="0" iyy="8.65364549e-05" iyz="0" izz="0.00017306408"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.001"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.001"/></geometry></collision>
  </link>
  <!-- side panel: Al 6061-T6 plate 140 x 140 x 1 mm filling the nz face between the frame bars: 0.052979 kg -->
  <link name="panel_nz">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0529788"/>
      <inertia ixx="8.65364549e-05" ixy="0" ixz="0" iyy="8.65364549e-05" iyz="0" izz="0.00017306408"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.001"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.001"/></geometry></collision>
  </link>
  <!-- circuit board 1 (tray): FR-4 130 x 130 x 2 mm, components homogenised into the laminate: 0.062530 kg -->
  <link name="board_1">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06253"/>
      <inertia ixx="8.808392667e-05" ixy="0" ixz="0" iyy="8.808392667e-05" iyz="0" izz="0.0001761261667"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry><material name="fr4"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry></collision>
  </link>
  <!-- circuit board 2 (tray): FR-4 130 x 130 x 2 mm, components homogenised into the laminate: 0.062530 kg -->
  <link name="board_2">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06253"/>
      <inertia ixx="8.808392667e-05" ixy="0" ixz="0" iyy="8.808392667e-05" iyz="0" izz="0.0001761261667"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry><material name="fr4"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry></collision>
  </link>
  <!-- circuit board 3 (tray): FR-4 130 x 130 x 2 mm, components homogenised into the laminate: 0.062530 kg -->
  <link name="board_3">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06253"/>
      <inertia ixx="8.808392667e-05" ixy="0" ixz="0" iyy="8.808392667e-05" iyz="0" izz="0.0001761261667"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry><material name="fr4"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry></collision>
  </link>
  <!-- circuit board 4 (tray): FR-4 130 x 130 x 2 mm, components homogenised into the laminate: 0.062530 kg -->
  <link name="board_4">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06253"/>
      <inertia ixx="8.808392667e-05" ixy="0" ixz="0" iyy="8.808392667e-05" iyz="0" izz="0.0001761261667"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry><material name="fr4"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.13 0.002"/></geometry></collision>
  </link>
  <!-- transmitter: hollow Al 6061-T6 box 60 x 50 x 20 mm, 1 mm wall (its board's mass in board_4): 0.026727 kg -->
  <link name="transmitter">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.026727264"/>
      <inertia ixx="9.529350816e-06" ixy="0" ixz="0" iyy="1.243085914e-05" iyz="0" izz="1.84626577e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.05 0.02"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.05 0.02"/></geometry></collision>
  </link>
  <!-- battery: solid Al 6061-T6 block 60 x 45 x 12.20 mm standing in for a Li-ion pack (thickness closes the 800 g): 0.089051 kg -->
  <link name="battery">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.089050936"/>
      <inertia ixx="1.613222415e-05" ixy="0" ixz="0" iyy="2.78201595e-05" iyz="0" izz="4.174262625e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.045 0.0122019342"/></geometry><material name="al6061_t6"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.045 0.0122019342"/></geometry></collision>
  </link>
  <joint name="panel_px_mount" type="fixed"><parent link="frame"/><child link="panel_px"/>
    <origin xyz="0.0745 0 0" rpy="0 0 0"/></joint>
  <joint name="panel_nx_mount" type="fixed"><parent link="frame"/><child link="panel_nx"/>
    <origin xyz="-0.0745 0 0" rpy="0 0 0"/></joint>
  <joint name="panel_py_mount" type="fixed"><parent link="frame"/><child link="panel_py"/>
    <origin xyz="0 0.0745 0" rpy="0 0 0"/></joint>
  <joint name="panel_ny_mount" type="fixed"><parent link="frame"/><child link="panel_ny"/>
    <origin xyz="0 -0.0745 0" rpy="0 0 0"/></joint>
  <joint name="panel_pz_mount" type="fixed"><parent link="frame"/><child link="panel_pz"/>
    <origin xyz="0 0 0.0745" rpy="0 0 0"/></joint>
  <joint name="panel_nz_mount" type="fixed"><parent link="frame"/><child link="panel_nz"/>
    <origin xyz="0 0 -0.0745" rpy="0 0 0"/></joint>
  <joint name="board_1_mount" type="fixed"><parent link="frame"/><child link="board_1"/>
    <origin xyz="0 0 -0.045" rpy="0 0 0"/></joint>
  <joint name="board_2_mount" type="fixed"><parent link="frame"/><child link="board_2"/>
    <origin xyz="0 0 -0.015" rpy="0 0 0"/></joint>
  <joint name="board_3_mount" type="fixed"><parent link="frame"/><child link="board_3"/>
    <origin xyz="0 0 0.015" rpy="0 0 0"/></joint>
  <joint name="board_4_mount" type="fixed"><parent link="frame"/><child link="board_4"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/></joint>
  <joint name="transmitter_mount" type="fixed"><parent link="board_4"/><child link="transmitter"/>
    <origin xyz="0 0 0.011" rpy="0 0 0"/></joint>
  <joint name="battery_mount" type="fixed"><parent link="board_1"/><child link="battery"/>
    <origin xyz="0 0 0.007100967101" rpy="0 0 0"/></joint>
</robot>
