<?xml version="1.0"?>
<!--
  panda: a 7-DOF collaborative lab arm with the kinematics of the Franka Emika Panda: its published
  modified Denavit-Hartenberg parameters, joint ranges and joint rate limits. The link geometry is
  zerog's own, a few capsules and cylinders per link following the arm's outline, written as STL
  meshes by scripts/make_panda_arm.py (which also writes this file: edit the script, not this).
  Each collision element is one closed convex mesh, which zerog turns into a convex hull; each
  link draws with a finer visual mesh. Masses are left out: the arm is kinematic in zerog.
  The tool frame tool0 sits on the flange face, z along the approach, y the gripper's closing
  direction, turned -45 degrees about the flange axis as the Panda's hand is.
-->
<robot name="panda">
  <link name="panda_link0">
    <visual><geometry><mesh filename="meshes/panda_link0_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link0_collision0.stl"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <visual><geometry><mesh filename="meshes/panda_link1_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link1_collision0.stl"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/panda_link1_collision1.stl"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <visual><geometry><mesh filename="meshes/panda_link2_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link2_collision0.stl"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <visual><geometry><mesh filename="meshes/panda_link3_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link3_collision0.stl"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/panda_link3_collision1.stl"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <visual><geometry><mesh filename="meshes/panda_link4_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link4_collision0.stl"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <visual><geometry><mesh filename="meshes/panda_link5_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link5_collision0.stl"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/panda_link5_collision1.stl"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <visual><geometry><mesh filename="meshes/panda_link6_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link6_collision0.stl"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <visual><geometry><mesh filename="meshes/panda_link7_visual.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/panda_link7_collision0.stl"/></geometry></collision>
  </link>
  <link name="panda_link8"/>
  <link name="tool0"/>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0.0 0.0 0.333" rpy="0.0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0.0 -0.316 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0.0 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0.0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0.0 0.0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_flange" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="panda_link8"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
</robot>
