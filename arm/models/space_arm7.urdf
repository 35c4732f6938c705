<?xml version="1.0"?>
<!--
  space_arm7: a 7-DOF arm with the joint layout of the Space Station Remote Manipulator System
  (SSRMS, Canadarm2) scaled to a lab: shoulder roll, yaw, pitch; elbow pitch; wrist pitch, yaw,
  roll. SSRMS is 17.6 m long with two 7.1 m booms and symmetric three-joint shoulder and wrist
  groups with perpendicular offsets between the joints; here the booms are 0.50 m and the joint
  offsets 0.10 m (about 1:14), giving a reach of 1.4 m from the shoulder to the tool frame.
  The three pitch axes are parallel, as on SSRMS. Joint ranges are ±270° (SSRMS), joint rates
  are those of a lab arm (SSRMS moves at a few degrees per second; a lab emulator must be
  faster than the target it captures). Masses are nominal: the arm is kinematic in zerog.
  Collision geometry: cylinders along each link and a box flange, convex primitives only.
  The tool frame tool0 sits on the flange face: z along the approach, y the gripper's closing
  direction.
-->
<robot name="space_arm7">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="shoulder_roll_link">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.10"/></geometry>
    </collision>
  </link>
  <link name="shoulder_yaw_link">
    <collision>
      <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.10"/></geometry>
    </collision>
  </link>
  <link name="upper_boom_link">
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.42"/></geometry>
    </collision>
  </link>
  <link name="lower_boom_link">
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.42"/></geometry>
    </collision>
  </link>
  <link name="wrist_pitch_link">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="wrist_yaw_link">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="wrist_roll_link">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="shoulder_roll" type="revolute">
    <parent link="base_link"/><child link="shoulder_roll_link"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.712" upper="4.712" velocity="1.0" effort="100"/>
  </joint>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="shoulder_roll_link"/><child link="shoulder_yaw_link"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-4.712" upper="4.712" velocity="1.0" effort="100"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder_yaw_link"/><child link="upper_boom_link"/>
    <origin xyz="0 0.10 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="1.0" effort="100"/>
  </joint>
  <joint name="elbow_pitch" type="revolute">
    <parent link="upper_boom_link"/><child link="lower_boom_link"/>
    <origin xyz="0 0 0.50" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="1.2" effort="100"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="lower_boom_link"/><child link="wrist_pitch_link"/>
    <origin xyz="0 0 0.50" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="1.5" effort="50"/>
  </joint>
  <joint name="wrist_yaw" type="revolute">
    <parent link="wrist_pitch_link"/><child link="wrist_yaw_link"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-4.712" upper="4.712" velocity="1.5" effort="50"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_yaw_link"/><child link="wrist_roll_link"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.712" upper="4.712" velocity="1.5" effort="50"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="wrist_roll_link"/><child link="tool0"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
</robot>
