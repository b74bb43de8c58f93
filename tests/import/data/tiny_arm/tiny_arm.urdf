<?xml version="1.0"?>
<!-- A small test robot for the URDF import (tests/import): every joint type
     the importer reads, a mesh of each format, a link without geometry to
     fold, a joint outside the chain to fix, a package:// mesh path. -->
<robot name="tiny_arm">
  <link name="base">
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.2 0.2 0.05"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0 0 0" rpy="0.1 0 0"/><geometry><mesh filename="package://tiny_arm/meshes/link.stl"/></geometry></collision>
  </link>
  <link name="link3">
    <collision><origin xyz="0.01 0 0.02" rpy="0 0.3 0"/><geometry><mesh filename="meshes/ellipsoid.obj" scale="1 1 1.5"/></geometry></collision>
  </link>
  <link name="flange"/>
  <link name="tool0"/>
  <link name="finger_with_a_name_longer_than_31_characters">
    <collision><origin xyz="0 0 0.03"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.05" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.02 0 0.2" rpy="0.3 -0.2 0.1"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-0.05" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="flange"/>
    <origin xyz="0 0 0.1" rpy="0 1.5707963 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.0" effort="1" velocity="1"/>
  </joint>
  <joint name="flange_tool" type="fixed">
    <parent link="flange"/><child link="tool0"/>
    <origin xyz="0 0 0.04" rpy="0 0 -0.7853981634"/>
  </joint>
  <joint name="finger_joint" type="revolute">
    <parent link="tool0"/><child link="finger_with_a_name_longer_than_31_characters"/>
    <origin xyz="0.03 0 0.01"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
</robot>
