<!-- UR3 arm. At qpos = 0 every body frame is aligned with the world and sits
     on its joint, at the seed's Table 1 (joint 4 at y = 0.027: the report's
     0.27 is a typo); joint axes are Table 2's omega. Masses after UR's
     published link masses (about 10.6 kg, 11.1 kg with the hand). Ranges,
     speed and torque limits from the UR3 datasheet: +-360 deg on every joint;
     180 deg/s for base, shoulder, elbow and 360 deg/s for the wrists (the
     velocity actuators' ctrlrange, read by the controller); 56/56/28/12/12/12 N m
     (the actuators' forcerange). Armature models the reflected rotor inertia
     of the 101:1 harmonic drives. -->
<mujoco>
  <body name="base" pos="0 0 0" childclass="robot">
    <geom name="base" type="cylinder" size="0.064 0.043" pos="0 0 0.043" mass="2.0"/>
    <body name="shoulder_link" pos="0 0 0">
      <joint name="shoulder_pan" axis="0 0 1" range="-6.2832 6.2832"/>
      <geom type="cylinder" size="0.046 0.035" pos="0 0 0.117" mass="1.2"/>
      <geom type="cylinder" size="0.046 0.06" pos="0 0.06 0.152" euler="1.5708 0 0" mass="0.8"/>
      <body name="upper_arm_link" pos="0 0.12 0.152">
        <joint name="shoulder_lift" axis="0 1 0" range="-6.2832 6.2832"/>
        <geom type="capsule" fromto="0.04 0 0 0.21 0 0" size="0.038" mass="2.6"/>
        <geom type="cylinder" size="0.046 0.04" pos="0 0 0" euler="1.5708 0 0" mass="0.82"/>
        <body name="forearm_link" pos="0.244 0 0">
          <joint name="elbow" axis="0 1 0" range="-6.2832 6.2832"/>
          <geom type="cylinder" size="0.038 0.05" pos="0 -0.045 0" euler="1.5708 0 0" mass="0.4"/>
          <geom type="capsule" fromto="0.03 -0.093 0 0.19 -0.093 0" size="0.03" mass="0.86"/>
          <body name="wrist_1_link" pos="0.213 -0.093 0">
            <joint name="wrist_1" class="wrist" axis="0 1 0" range="-6.2832 6.2832"/>
            <geom type="cylinder" size="0.032 0.045" pos="0 0.045 0" euler="1.5708 0 0" mass="0.8"/>
            <body name="wrist_2_link" pos="0 0.083 0">
              <joint name="wrist_2" class="wrist" axis="1 0 0" range="-6.2832 6.2832"/>
              <geom type="cylinder" size="0.032 0.04" pos="0.043 0 0" euler="0 1.5708 0" mass="0.8"/>
              <body name="wrist_3_link" pos="0.083 0 0">
                <joint name="wrist_3" class="wrist" axis="0 1 0" range="-6.2832 6.2832"/>
                <geom type="cylinder" size="0.032 0.041" pos="0 0.041 0" euler="1.5708 0 0" mass="0.35"/>
                <!-- End-effector frame M of the seed (Table 1, "End Effector"). -->
                <site name="ee" pos="0 0.141 0.0535" xyaxes="0 1 0 0 0 -1" size="0.006" rgba="0 0.6 1 0.6" group="3"/>
                <include file="hand.xml"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
