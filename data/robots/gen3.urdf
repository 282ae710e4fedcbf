<?xml version="1.0"?>
<!-- The Kinova Gen3 7-DoF arm (no vision module, no gripper), written for smclab from the maker's
     published parameters: each link's mass, centre of mass and inertia tensor (about the centre of
     mass, in the link's frame), the joint frames, ranges, torque and speed limits as Kinova
     publish them in their robot description (Kinovarobotics/ros_kortex, kortex_description,
     arms/gen3/7dof/urdf/GEN3_URDF_V12.urdf) and in the Gen3 user guide (joint ranges: joints 2, 4
     and 6 +-2.41, +-2.66 and +-2.23 rad, the others continuous; actuators: 39 N m on joints 1-4,
     9 N m on joints 5-7).
     Ours: the angles Kinova print as 1.5708 and 3.1416 are read as pi/2 and pi (the rounded ones
     would tilt each joint frame by 4e-6 to 7e-6 rad); no meshes, no rotor inertia and no friction
     (Kinova publish none: give plant.armature for a drive's); the fixed base link's own inertia
     is left out (it does not move). Units: m, rad, kg, kg m^2, N m, rad/s. docs/robots.md. -->
<robot name="kinova_gen3">
  <link name="base_link"/>
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15643" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="0.8727"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="-2.3e-05 -0.010364 -0.07336" rpy="0 0 0"/>
      <mass value="1.3773"/>
      <inertia ixx="0.00457" ixy="1e-06" ixz="2e-06" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <origin xyz="0 0.005375 -0.12838" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="39" velocity="0.8727"/>
  </joint>
  <link name="half_arm_1_link">
    <inertial>
      <origin xyz="-4.4e-05 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.011088" ixy="5e-06" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
  </link>
  <joint name="joint_3" type="continuous">
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="0.8727"/>
  </joint>
  <link name="half_arm_2_link">
    <inertial>
      <origin xyz="-4.4e-05 -0.006641 -0.117892" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.010932" ixy="0" ixz="-7e-06" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="half_arm_2_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0.006375 -0.21038" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="39" velocity="0.8727"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-1.8e-05 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.9302"/>
      <inertia ixx="0.008147" ixy="-1e-06" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
  </link>
  <joint name="joint_5" type="continuous">
    <parent link="forearm_link"/>
    <child link="spherical_wrist_1_link"/>
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="0.8727"/>
  </joint>
  <link name="spherical_wrist_1_link">
    <inertial>
      <origin xyz="1e-06 -0.009432 -0.063883" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="spherical_wrist_1_link"/>
    <child link="spherical_wrist_2_link"/>
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" effort="9" velocity="0.8727"/>
  </joint>
  <link name="spherical_wrist_2_link">
    <inertial>
      <origin xyz="1e-06 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
  </link>
  <joint name="joint_7" type="continuous">
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="0.8727"/>
  </joint>
  <link name="bracelet_link">
    <inertial>
      <origin xyz="-0.000281 -0.011402 -0.029798" rpy="0 0 0"/>
      <mass value="0.5006"/>
      <inertia ixx="0.000587" ixy="3e-06" ixz="3e-06" iyy="0.000369" iyz="0.000118" izz="0.000609"/>
    </inertial>
  </link>
  <!-- The tool flange: 61.5 mm beyond the bracelet, z out of the arm (payload.com and plant.tool
       are measured here). -->
  <joint name="end_effector" type="fixed">
    <parent link="bracelet_link"/>
    <child link="end_effector_link"/>
    <origin xyz="0 0 -0.061525" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="end_effector_link"/>
</robot>
