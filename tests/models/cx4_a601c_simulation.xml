<mujoco model="cx4_a601c">
  <!--
    Epson CX4-A601C six-axis arm: kinematic simulation model.
    Kinematics (body offsets, joint axes and ranges, tool and TCP) follow the reviewed table in
    models/cx4_a601c.kinematics.toml; geoms and inertials are plausible primitives, not the
    vendor's CAD. Z-up, base at the world origin, zero pose stretched along -X.
  -->
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="cx4">
      <joint type="hinge" damping="0.5" armature="0.01"/>
      <geom type="capsule" contype="0" conaffinity="0" rgba="0.85 0.85 0.88 1"/>
      <default class="accent">
        <geom rgba="0.15 0.35 0.75 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="0.5 -1 1.5" dir="-0.3 0.6 -1"/>
    <body name="base" childclass="cx4">
      <inertial pos="0 0 0.08" mass="4.0" diaginertia="0.02 0.02 0.015"/>
      <geom name="base_plate" type="cylinder" size="0.09 0.01" pos="0 0 0.01"/>
      <geom name="base_column" type="cylinder" size="0.065 0.083" pos="0 0 0.093"/>
      <body name="link1" pos="0 0 0.176">
        <inertial pos="-0.02 0 0.07" mass="2.5" diaginertia="0.01 0.01 0.008"/>
        <joint name="j1" axis="0 0 1" range="-3.141593 3.141593"/>
        <geom name="link1_column" size="0.055" fromto="0 0 0 0 0 0.11"/>
        <geom name="link1_boom" size="0.05" fromto="0 0 0.11 -0.06 0 0.144"/>
        <body name="link2" pos="-0.06 0 0.144">
          <inertial pos="0 0 0.13" mass="2.0" diaginertia="0.015 0.015 0.003"/>
          <joint name="j2" axis="0 1 0" range="-2.705260 1.169371"/>
          <geom name="shoulder_hub" class="accent" type="cylinder" size="0.05 0.055" quat="1 1 0 0"/>
          <geom name="upper_arm" size="0.04" fromto="0 0 0 0 0 0.26"/>
          <body name="link3" pos="0 0 0.260">
            <inertial pos="-0.1 0 0.03" mass="1.4" diaginertia="0.002 0.008 0.008"/>
            <joint name="j3" axis="0 1 0" range="-1.099557 3.368485"/>
            <geom name="elbow_hub" class="accent" type="cylinder" size="0.042 0.045" quat="1 1 0 0"/>
            <geom name="elbow_riser" size="0.035" fromto="0 0 0 0 0 0.03"/>
            <body name="link4" pos="-0.28 0 0.030">
              <inertial pos="0.1 0 0" mass="1.0" diaginertia="0.001 0.004 0.004"/>
              <joint name="j4" axis="1 0 0" range="-4.712389 4.712389"/>
              <geom name="forearm" size="0.032" fromto="0 0 0 0.28 0 0"/>
              <body name="link5" pos="0 0 0">
                <inertial pos="0 0 0" mass="0.5" diaginertia="0.0004 0.0004 0.0004"/>
                <joint name="j5" axis="0 1 0" range="-2.356194 2.356194"/>
                <geom name="wrist_hub" class="accent" type="cylinder" size="0.03 0.035" quat="1 1 0 0"/>
                <body name="link6" pos="0 0 0">
                  <inertial pos="-0.05 0 0" mass="0.3" diaginertia="0.0002 0.0003 0.0003"/>
                  <joint name="j6" axis="1 0 0" range="-9.424778 9.424778"/>
                  <geom name="wrist_flange_stem" size="0.025" fromto="0 0 0 -0.0725 0 0"/>
                  <body name="gripper_mount" pos="-0.0725 0 0.002535">
                    <inertial pos="-0.024 0 0" mass="0.25" diaginertia="0.0001 0.0002 0.0002"/>
                    <geom name="flange_plate" class="accent" type="cylinder" size="0.035 0.004" quat="1 0 1 0"/>
                    <geom name="gripper_body" type="box" size="0.02 0.03 0.015" pos="-0.022 0 0"/>
                    <geom name="finger_left" type="box" size="0.006 0.004 0.008" pos="-0.042 0.012 0"/>
                    <geom name="finger_right" type="box" size="0.006 0.004 0.008" pos="-0.042 -0.012 0"/>
                    <site name="end_effector" pos="-0.048 0 0" size="0.004" rgba="1 0.2 0.2 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
