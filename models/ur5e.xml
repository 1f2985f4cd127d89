<!-- UR5e arm with a Robotiq 2F-140-like two-finger gripper, written for the EC-AIF cell.
     Kinematics: UR5e standard DH (d1 0.1625, a2 -0.425, a3 -0.3922, d4 0.1333, d5 0.0997,
     d6 0.0996 m; alpha pi/2 0 0 pi/2 -pi/2 0); each body below is the DH frame of its joint.
     Link masses 3.761 8.058 2.846 1.37 1.3 0.365 kg, base 4 kg; joint limits +-2 pi
     (elbow +-pi), torque 150 N m (big joints) / 28 N m (wrists). Geoms are primitives.
     The base pose is the one of the cell (docs/models.md, scenarios/data/paper.yaml: base).
     Gripper: two mirrored slide fingers (0..0.070 m each: 140 mm stroke) coupled by an equality
     joint, one force-limited (40 N) position servo `ur5e_gripper` (ctrl: left finger target, m).
     Collision groups: bit 1 table/object, bit 2 UR5e, bit 4 COBOTTA; an arm never collides with
     itself, but with the table, the object and the other arm. -->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.004" integrator="implicit" cone="elliptic" impratio="10"/>

  <default>
    <default class="ur5e">
      <joint damping="1" armature="0.1" frictionloss="0"/>
      <geom type="capsule" contype="2" conaffinity="5" condim="3" friction="0.8 0.02 0.001"
            material="ur5e_grey" group="2"/>
      <general ctrllimited="true" forcelimited="true" biastype="affine" dyntype="none"
               gaintype="fixed"/>
      <default class="ur5e_big">
        <general gainprm="4000" biasprm="0 -4000 -400" forcerange="-150 150"/>
      </default>
      <default class="ur5e_wrist">
        <joint armature="0.05"/>
        <general gainprm="800" biasprm="0 -800 -60" forcerange="-28 28"/>
      </default>
      <default class="ur5e_finger">
        <joint type="slide" damping="5" armature="0.5" range="0 0.07"/>
        <geom type="box" material="ur5e_black"/>
      </default>
      <default class="ur5e_pad">
        <geom type="box" size="0.00375 0.015 0.02" condim="4" friction="1.5 0.02 0.002"
              priority="1" solref="0.005 1" solimp="0.95 0.99 0.001" material="ur5e_pad"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="ur5e_grey" rgba="0.72 0.74 0.78 1"/>
    <material name="ur5e_blue" rgba="0.25 0.55 0.80 1"/>
    <material name="ur5e_black" rgba="0.15 0.15 0.17 1"/>
    <material name="ur5e_pad" rgba="0.35 0.35 0.38 1"/>
  </asset>

  <worldbody>
    <body name="ur5e_base" pos="-0.40 0.40 0" euler="0 0 0" childclass="ur5e">
      <inertial pos="0 0 0.03" mass="4" diaginertia="0.0061 0.0061 0.01"/>
      <geom name="ur5e_base_geom" type="cylinder" size="0.075 0.03" pos="0 0 0.03"
            material="ur5e_black"/>
      <body name="ur5e_shoulder_link">
        <inertial pos="0 0 0.1" mass="3.761" diaginertia="0.0103 0.0103 0.0067"/>
        <joint name="ur5e_shoulder_pan" axis="0 0 1" range="-6.2832 6.2832"/>
        <geom name="ur5e_shoulder_geom" type="cylinder" size="0.06 0.055" pos="0 0 0.115"
              material="ur5e_blue"/>
        <body name="ur5e_upper_arm_link" pos="0 0 0.1625" quat="0.70710678 0.70710678 0 0">
          <inertial pos="-0.2125 0 0.138" mass="8.058" diaginertia="0.0151 0.1339 0.1339"/>
          <joint name="ur5e_shoulder_lift" axis="0 0 1" range="-6.2832 6.2832"/>
          <geom name="ur5e_shoulder_joint_geom" type="cylinder" size="0.06 0.07" pos="0 0 0.07"
                material="ur5e_blue"/>
          <geom name="ur5e_upper_arm_geom" size="0.054" fromto="-0.06 0 0.138 -0.37 0 0.138"/>
          <body name="ur5e_forearm_link" pos="-0.425 0 0">
            <inertial pos="-0.196 0 0.007" mass="2.846" diaginertia="0.0040 0.0400 0.0400"/>
            <joint name="ur5e_elbow" axis="0 0 1" range="-3.1416 3.1416"/>
            <geom name="ur5e_elbow_geom" type="cylinder" size="0.055 0.072" pos="0 0 0.075"
                  material="ur5e_blue"/>
            <geom name="ur5e_forearm_geom" size="0.04" fromto="-0.05 0 0.007 -0.345 0 0.007"/>
            <body name="ur5e_wrist_1_link" pos="-0.3922 0 0">
              <inertial pos="0 0 0.127" mass="1.37" diaginertia="0.0025 0.0025 0.0022"/>
              <joint name="ur5e_wrist_1" class="ur5e_wrist" axis="0 0 1" range="-6.2832 6.2832"/>
              <geom name="ur5e_wrist_1_geom" type="cylinder" size="0.045 0.06" pos="0 0 0.073"
                    material="ur5e_blue"/>
              <body name="ur5e_wrist_2_link" pos="0 0 0.1333" quat="0.70710678 0.70710678 0 0">
                <inertial pos="0 0 0.1" mass="1.3" diaginertia="0.0022 0.0022 0.0021"/>
                <joint name="ur5e_wrist_2" class="ur5e_wrist" axis="0 0 1"
                       range="-6.2832 6.2832"/>
                <geom name="ur5e_wrist_2_geom" type="cylinder" size="0.045 0.05" pos="0 0 0.05"
                      material="ur5e_blue"/>
                <body name="ur5e_wrist_3_link" pos="0 0 0.0997" quat="0.70710678 -0.70710678 0 0">
                  <inertial pos="0 0 0.08" mass="0.365" diaginertia="0.0003 0.0003 0.0003"/>
                  <joint name="ur5e_wrist_3" class="ur5e_wrist" axis="0 0 1"
                         range="-6.2832 6.2832"/>
                  <geom name="ur5e_wrist_3_geom" type="cylinder" size="0.045 0.04" pos="0 0 0.05"
                        material="ur5e_grey"/>
                  <!-- flange at z 0.0996: the 2F-140-like gripper hangs from it along +z -->
                  <body name="ur5e_gripper_base" pos="0 0 0.0996">
                    <inertial pos="0 0 0.06" mass="0.9" diaginertia="0.002 0.002 0.001"/>
                    <geom name="ur5e_coupling_geom" type="cylinder" size="0.038 0.009"
                          pos="0 0 0.009" material="ur5e_black"/>
                    <geom name="ur5e_palm_geom" type="box" size="0.045 0.034 0.045"
                          pos="0 0 0.063" material="ur5e_black"/>
                    <site name="ur5e_tcp" pos="0 0 0.2" size="0.006" rgba="1 0.2 0.2 1"
                          group="3"/>
                    <body name="ur5e_finger_left_link">
                      <inertial pos="0.015 0 0.15" mass="0.08" diaginertia="6e-5 6e-5 1e-5"/>
                      <joint name="ur5e_finger_left" class="ur5e_finger" axis="1 0 0"/>
                      <geom name="ur5e_finger_left_geom" class="ur5e_finger"
                            size="0.005 0.015 0.046" pos="0.0125 0 0.154"/>
                      <geom name="ur5e_pad_left" class="ur5e_pad" pos="0.00375 0 0.2"/>
                    </body>
                    <body name="ur5e_finger_right_link">
                      <inertial pos="-0.015 0 0.15" mass="0.08" diaginertia="6e-5 6e-5 1e-5"/>
                      <joint name="ur5e_finger_right" class="ur5e_finger" axis="-1 0 0"/>
                      <geom name="ur5e_finger_right_geom" class="ur5e_finger"
                            size="0.005 0.015 0.046" pos="-0.0125 0 0.154"/>
                      <geom name="ur5e_pad_right" class="ur5e_pad" pos="-0.00375 0 0.2"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="ur5e_finger_mirror" joint1="ur5e_finger_right" joint2="ur5e_finger_left"
           polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <general name="ur5e_shoulder_pan_servo" class="ur5e_big" joint="ur5e_shoulder_pan"
             ctrlrange="-6.2832 6.2832"/>
    <general name="ur5e_shoulder_lift_servo" class="ur5e_big" joint="ur5e_shoulder_lift"
             ctrlrange="-6.2832 6.2832"/>
    <general name="ur5e_elbow_servo" class="ur5e_big" joint="ur5e_elbow"
             ctrlrange="-3.1416 3.1416"/>
    <general name="ur5e_wrist_1_servo" class="ur5e_wrist" joint="ur5e_wrist_1"
             ctrlrange="-6.2832 6.2832"/>
    <general name="ur5e_wrist_2_servo" class="ur5e_wrist" joint="ur5e_wrist_2"
             ctrlrange="-6.2832 6.2832"/>
    <general name="ur5e_wrist_3_servo" class="ur5e_wrist" joint="ur5e_wrist_3"
             ctrlrange="-6.2832 6.2832"/>
    <general name="ur5e_gripper" class="ur5e" joint="ur5e_finger_left" ctrlrange="0 0.07"
             gainprm="3000" biasprm="0 -3000 -60" forcerange="-40 40"/>
  </actuator>
</mujoco>
