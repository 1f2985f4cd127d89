<!-- DENSO COBOTTA CVR038 with its 30 mm electric parallel gripper, written for the EC-AIF cell.
     Joint origins (m, each in the previous joint's frame): J2 (0 0 0.180), J3 (0 0 0.165),
     J4 (-0.012 0.020 0.088), J5 (0 -0.020 0.0895), J6 (0 -0.0445 0.042); axes z y y z y z.
     Limits: J1 +-150 deg, J2 -60..100, J3 18..140 (q3 = 0 is out of range), J4 +-170,
     J5 -95..135, J6 +-170. Reach 342.5 mm (J2 to J5); total mass about 4 kg. Geoms are
     primitives. A robot file of the cell (docs/models.md): names carry no prefix (the scenario
     gives it), the base body has no pose (the scenario's `base` places it), and <custom> states
     what the skills need to drive the arm.
     Gripper: two mirrored slide fingers (0..0.015 m each: 30 mm opening) coupled by an
     equality joint, one force-limited (20 N) position servo `gripper`.
     Collision groups: bit 1 table/object, bit 2 UR5e, bit 4 COBOTTA. -->
<mujoco model="cobotta">
  <compiler angle="radian" autolimits="true"/>

  <!-- what the skills need (sim/robot_model.h): names without the prefix; speeds are the largest
       joint speed of a motion, rad/s, at or below the fastest joint's 1.11 rad/s (the max-norm
       profile lets the slower joints, rated 0.40 rad/s, move up to the same speed) -->
  <custom>
    <text name="arm_joints" data="j1 j2 j3 j4 j5 j6"/>
    <text name="arm_servos" data="j1_servo j2_servo j3_servo j4_servo j5_servo j6_servo"/>
    <text name="tool_site" data="tcp"/>
    <text name="gripper" data="gripper"/>
    <text name="fingers" data="finger_left finger_right"/>
    <text name="pads" data="pad_left pad_right"/>
    <!-- gripper ctrl (one finger's opening, m) at rest, and when approaching or releasing (its
         full 15 mm) -->
    <numeric name="gripper_rest" data="0.012"/>
    <numeric name="gripper_open" data="0.015"/>
    <numeric name="free_speed" data="1.0"/>
    <numeric name="carry_speed" data="0.8"/>
    <numeric name="approach_speed" data="1.0"/>
    <numeric name="lift_speed" data="0.6"/>
    <numeric name="grasp_yaw" data="1.5707963267948966"/>
    <numeric name="grasp_height" data="0.024"/>
  </custom>

  <default>
    <default class="arm">
      <joint damping="0.5" armature="0.02"/>
      <geom type="capsule" contype="4" conaffinity="3" condim="3" friction="0.8 0.02 0.001"
            material="white" group="2"/>
      <general ctrllimited="true" forcelimited="true" biastype="affine" dyntype="none"
               gaintype="fixed"/>
      <default class="big">
        <general gainprm="300" biasprm="0 -300 -20" forcerange="-20 20"/>
      </default>
      <default class="wrist">
        <joint armature="0.01" damping="0.1"/>
        <general gainprm="60" biasprm="0 -60 -3" forcerange="-6 6"/>
      </default>
      <default class="finger">
        <joint type="slide" damping="2" armature="0.1" range="0 0.015"/>
        <geom type="box" material="black"/>
      </default>
      <default class="pad">
        <geom type="box" size="0.003 0.008 0.015" condim="4" friction="1.5 0.02 0.002"
              priority="1" solref="0.005 1" solimp="0.95 0.99 0.001" material="pad"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="white" rgba="0.92 0.92 0.90 1"/>
    <material name="black" rgba="0.12 0.12 0.14 1"/>
    <material name="pad" rgba="0.30 0.30 0.33 1"/>
  </asset>

  <worldbody>
    <body name="base" childclass="arm">
      <inertial pos="0 0 0.04" mass="1.2" diaginertia="0.002 0.002 0.002"/>
      <geom name="base_geom" type="cylinder" size="0.06 0.045" pos="0 0 0.045"
            material="black"/>
      <body name="link1">
        <inertial pos="0 0 0.13" mass="0.9" diaginertia="0.0012 0.0012 0.0008"/>
        <joint name="j1" axis="0 0 1" range="-2.618 2.618"/>
        <geom name="link1_geom" type="cylinder" size="0.045 0.04" pos="0 0 0.13"/>
        <body name="link2" pos="0 0 0.18">
          <inertial pos="0 0 0.08" mass="0.75" diaginertia="0.0019 0.0019 0.0004"/>
          <joint name="j2" axis="0 1 0" range="-1.0472 1.7453"/>
          <geom name="shoulder_geom" type="cylinder" size="0.04 0.038"
                quat="0.70710678 0.70710678 0 0"/>
          <geom name="link2_geom" size="0.032" fromto="0 0 0.03 0 0 0.14"/>
          <body name="link3" pos="0 0 0.165">
            <inertial pos="-0.006 0.01 0.045" mass="0.5" diaginertia="0.0005 0.0005 0.0002"/>
            <joint name="j3" axis="0 1 0" range="0.3142 2.4435"/>
            <geom name="elbow_geom" type="cylinder" size="0.035 0.034"
                  quat="0.70710678 0.70710678 0 0"/>
            <geom name="link3_geom" size="0.028" fromto="-0.006 0.01 0.03 -0.012 0.02 0.088"/>
            <body name="link4" pos="-0.012 0.020 0.088">
              <inertial pos="0 -0.01 0.045" mass="0.35" diaginertia="0.0003 0.0003 0.0001"/>
              <joint name="j4" class="wrist" axis="0 0 1" range="-2.967 2.967"/>
              <geom name="link4_geom" size="0.026" fromto="0 0 0 0 -0.02 0.07"/>
              <body name="link5" pos="0 -0.020 0.0895">
                <inertial pos="0 -0.02 0.02" mass="0.25" diaginertia="0.0001 0.0001 0.0001"/>
                <joint name="j5" class="wrist" axis="0 1 0" range="-1.658 2.356"/>
                <geom name="wrist_geom" type="cylinder" size="0.027 0.03"
                      pos="0 -0.012 0" quat="0.70710678 0.70710678 0 0"/>
                <geom name="link5_geom" size="0.022" fromto="0 -0.04 0.0 0 -0.0445 0.03"/>
                <body name="link6" pos="0 -0.0445 0.042">
                  <inertial pos="0 0 0.04" mass="0.35" diaginertia="0.0002 0.0002 0.0001"/>
                  <joint name="j6" class="wrist" axis="0 0 1" range="-2.967 2.967"/>
                  <geom name="flange_geom" type="cylinder" size="0.02 0.004" pos="0 0 0.004"
                        material="black"/>
                  <geom name="palm_geom" type="box" size="0.026 0.02 0.026" pos="0 0 0.034"
                        material="black"/>
                  <site name="tcp" pos="0 0 0.09" size="0.004" rgba="1 0.2 0.2 1" group="3"/>
                  <body name="finger_left_link">
                    <inertial pos="0.01 0 0.075" mass="0.02" diaginertia="2e-6 2e-6 1e-6"/>
                    <joint name="finger_left" class="finger" axis="1 0 0"/>
                    <geom name="finger_left_geom" class="finger"
                          size="0.004 0.008 0.008" pos="0.01 0 0.068"/>
                    <geom name="pad_left" class="pad" pos="0.003 0 0.09"/>
                  </body>
                  <body name="finger_right_link">
                    <inertial pos="-0.01 0 0.075" mass="0.02" diaginertia="2e-6 2e-6 1e-6"/>
                    <joint name="finger_right" class="finger" axis="-1 0 0"/>
                    <geom name="finger_right_geom" class="finger"
                          size="0.004 0.008 0.008" pos="-0.01 0 0.068"/>
                    <geom name="pad_right" class="pad" pos="-0.003 0 0.09"/>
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
    <joint name="finger_mirror" joint1="finger_right" joint2="finger_left"
           polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <general name="j1_servo" class="big" joint="j1" ctrlrange="-2.618 2.618"/>
    <general name="j2_servo" class="big" joint="j2" ctrlrange="-1.0472 1.7453"/>
    <general name="j3_servo" class="big" joint="j3" ctrlrange="0.3142 2.4435"/>
    <general name="j4_servo" class="wrist" joint="j4" ctrlrange="-2.967 2.967"/>
    <general name="j5_servo" class="wrist" joint="j5" ctrlrange="-1.658 2.356"/>
    <general name="j6_servo" class="wrist" joint="j6" ctrlrange="-2.967 2.967"/>
    <general name="gripper" class="arm" joint="finger_left" ctrlrange="0 0.015"
             gainprm="2000" biasprm="0 -2000 -20" forcerange="-20 20"/>
  </actuator>
</mujoco>
