<?xml version="1.0"?>
<!-- The x500 of data/vehicles/x500 written as an expanded URDF (test data): base_link inertial,
     rotor links placed by their joints, the motor plugins inside <gazebo>. -->
<robot name="x500_urdf">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02166666666666667" ixy="0" ixz="0" iyy="0.02166666666666667" iyz="0" izz="0.04000000000000001"/>
    </inertial>
  </link>
  <link name="arm"/>
  <joint name="arm_joint" type="fixed">
    <parent link="base_link"/>
    <child link="arm"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="rotor_0"/>
  <joint name="rotor_0_joint" type="continuous">
    <parent link="arm"/>
    <child link="rotor_0"/>
    <origin xyz="0.174 -0.174 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rotor_1"/>
  <joint name="rotor_1_joint" type="continuous">
    <parent link="arm"/>
    <child link="rotor_1"/>
    <origin xyz="-0.174 0.174 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rotor_2"/>
  <joint name="rotor_2_joint" type="continuous">
    <parent link="arm"/>
    <child link="rotor_2"/>
    <origin xyz="0.174 0.174 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rotor_3"/>
  <joint name="rotor_3_joint" type="continuous">
    <parent link="arm"/>
    <child link="rotor_3"/>
    <origin xyz="-0.174 -0.174 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <gazebo>
    <plugin filename="gz-sim-multicopter-motor-model-system" name="gz::sim::systems::MulticopterMotorModel">
      <linkName>rotor_0</linkName>
      <turningDirection>ccw</turningDirection>
      <maxRotVelocity>1000.0</maxRotVelocity>
      <motorConstant>8.54858e-06</motorConstant>
      <momentConstant>0.016</momentConstant>
      <motorNumber>0</motorNumber>
    </plugin>
    <plugin filename="gz-sim-multicopter-motor-model-system" name="gz::sim::systems::MulticopterMotorModel">
      <linkName>rotor_1</linkName>
      <turningDirection>ccw</turningDirection>
      <maxRotVelocity>1000.0</maxRotVelocity>
      <motorConstant>8.54858e-06</motorConstant>
      <momentConstant>0.016</momentConstant>
      <motorNumber>1</motorNumber>
    </plugin>
    <plugin filename="gz-sim-multicopter-motor-model-system" name="gz::sim::systems::MulticopterMotorModel">
      <linkName>rotor_2</linkName>
      <turningDirection>cw</turningDirection>
      <maxRotVelocity>1000.0</maxRotVelocity>
      <motorConstant>8.54858e-06</motorConstant>
      <momentConstant>0.016</momentConstant>
      <motorNumber>2</motorNumber>
    </plugin>
    <plugin filename="gz-sim-multicopter-motor-model-system" name="gz::sim::systems::MulticopterMotorModel">
      <linkName>rotor_3</linkName>
      <turningDirection>cw</turningDirection>
      <maxRotVelocity>1000.0</maxRotVelocity>
      <motorConstant>8.54858e-06</motorConstant>
      <momentConstant>0.016</momentConstant>
      <motorNumber>3</motorNumber>
    </plugin>
  </gazebo>
</robot>
