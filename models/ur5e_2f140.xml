<!-- UR5e arm with a Robotiq 2F-140 linkage gripper, written for the EC-AIF cell from the
     robots' published data (no Menagerie or ROS file was copied). The arm is models/ur5e.xml's
     (UR5e standard DH, masses, limits, servos); only the gripper differs. A robot file of the
     cell (docs/models.md): names carry no prefix, the base body has no pose, <custom> states what
     the skills need.

     Gripper (docs/models.md, "The 2F-140 linkage gripper"). From Robotiq's published 2F-140
     figures: stroke 0..140 mm, grip force 10..125 N, closing speed 30..250 mm/s, about 1 kg,
     fingers that close on an arc (the fingertips rise as they close). The link lengths are this
     model's own, chosen to give that stroke and arc: each finger is a parallelogram four-bar in
     the gripper's x-z plane,
       driver   hinge on the palm at A (+-0.040, 0, 0.071), inside the 90 mm palm, link 0.100 m
                to C (actuated);
       coupler  hinge at the driver's tip C; carries the fingertip plate (0..25 mm below C) and
                the pad (25..65 mm below C). An <equality joint> holds its hinge at the driver's
                angle, so it stays parallel to the palm: that parallelism is all the four-bar's
                second (follower) link does, and here it is this one constraint row instead of a
                follower body, its hinge and a 3-row connect closure. MuJoCo 2.2's implicit
                integrator costs about nv x nbody per step: the follower bodies and passive
                fingertip hinges of the first version made a physics step 1.5 times the slide
                fingers', this layout 1.16 times (docs/models.md).
     With one actuator for the whole gripper (4 hinges, 3 couplings: 1 degree of freedom) the
     fingers grasp as the real one does in its parallel (pinch) mode; the real one's
     encompassing mode, in which the fingertips curl around an object that stopped the links,
     is not modelled.
     As on the real gripper, the pivots sit near the centre and the links splay outward when
     fully open: a0 = asin(0.4) = 0.41152 rad (23.6 degrees) from the approach axis. Both
     hinges of a finger read the driver angle phi (rad): 0 = fully open (pad gap 140 mm),
     turning each link inward, along the approach axis at phi = a0 (gap 60 mm: the fingertips'
     lowest point, mid-stroke) and past it to phi_c = a0 + asin(0.3) = 0.71621 = closed (gap 0,
     the links 17.5 degrees inward). Pad gap = 2 (0.070 - 0.100 (sin a0 - sin(a0 - phi))); the
     pads' centre lies -0.0037424 + 0.100 (cos(a0 - phi) - cos a0) beyond the tool site along
     the approach axis (custom `finger_linkage`, sim::GripperKinematics): the tool site `tcp`
     is the pads' centre when closed; from fully open the pads sink 8.3 mm to mid-stroke, then
     rise 4.6 mm to closed.
     The bodies are drawn at phi = 0.5116843 (gap 40 mm, the rest opening): each hinge's ref is
     its angle there, so qpos0 satisfies every coupling.
     The two drivers are coupled by an <equality joint>; one force-limited position servo
     `gripper` (ctrl: driver angle, rad) drives both. Its force limit, 7.8 N m, gives a squeeze of
     7.8 / (2 * 0.100 cos(a0 - phi)) N at the pads: 39.8 N on the cell's 20 mm cube, 39.0 N at
     its least (links along the axis), 42.6 N on an object 140 mm wide; inside the datasheet's
     10..125 N. Damping sits
     where the drive is: servo kv 1.8 and driver damping 2.0 N m s/rad with armature 0.03
     kg m^2 (the motor and gear); the couplers have 0.01. The fingers close at about 190 mm/s
     per pad (datasheet 30..250 mm/s), overdamped at the target, no chatter
     (tests/worlds/gripper_2f140_test.cc).
     Contacts: the cell's physics options are the scene's (models/scene.xml, repeated in
     <option> below so that this file alone behaves the same): elliptic cones (Coulomb's cone)
     with impratio 10 (friction stiffer than the normal direction, so that a squeezed cube
     creeps less along the pads), implicit integration, dt 4 ms. Pads: boxes (a flat face on
     the cube's face), condim 4 (sliding and torsional friction: a cube held by two faces must
     not spin about the squeeze axis), friction 1.5 (rubber on plastic; priority 1, so the
     pad's friction wins over the object's 1.0), solref 0.005 (acts as 8 ms at dt 4 ms) and
     solimp 0.95 0.99 0.001: the 40 N squeeze sinks each pad about 0.8 mm into the cube (the
     held gap is 18.5 mm).
     Collision groups: bit 1 table/object, bit 2 UR5e, bit 4 COBOTTA; an arm never collides with
     itself (the fingers pass through each other's space and the palm's freely), but with the
     table, the object and the other arm. -->
<mujoco model="ur5e_2f140">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.004" integrator="implicit" cone="elliptic" impratio="10"/>

  <!-- what the skills need (sim/robot_model.h): names without the prefix; speeds are the largest
       joint speed of a motion, rad/s (UR5e limit 180 deg/s = 3.14); lengths in m, angles in rad -->
  <custom>
    <text name="arm_joints" data="shoulder_pan shoulder_lift elbow wrist_1 wrist_2 wrist_3"/>
    <text name="arm_servos"
          data="shoulder_pan_servo shoulder_lift_servo elbow_servo wrist_1_servo wrist_2_servo wrist_3_servo"/>
    <text name="tool_site" data="tcp"/>
    <text name="gripper" data="gripper"/>
    <!-- the drivers: each one's qpos is phi -->
    <text name="fingers" data="driver_left driver_right"/>
    <text name="pads" data="pad_left pad_right"/>
    <!-- the finger kinematics (sim::GripperKinematics): link length L, half gap when fully open
         w0, how far beyond the tool site the pads' centre lies when fully open d0 (m; negative:
         before it), and the links' angle outward from the approach axis when fully open a0
         (rad); with them the skills find the closing command, a0 - asin(sin a0 - w0 / L), and
         the tool's height over the table for an object of a given width -->
    <numeric name="finger_linkage" data="0.100 0.070 -0.0037424 0.4115168"/>
    <!-- gripper ctrl (driver angle phi, rad) at rest and when approaching or releasing: a 40 mm
         gap (10 mm each side of the cube; the pads rise 1.5 mm from 40 to 20 mm) -->
    <numeric name="gripper_rest" data="0.5116843"/>
    <numeric name="gripper_open" data="0.5116843"/>
    <numeric name="free_speed" data="3.0"/>
    <numeric name="carry_speed" data="1.2"/>
    <numeric name="approach_speed" data="1.5"/>
    <numeric name="lift_speed" data="0.8"/>
    <!-- yaw of the top-down grasp (symmetric under +pi) and the pads' centre above the table
         top in a grasp: 30 mm, so that the opened pads (20 mm half height, 1.5 mm lower than
         when closed on the cube) clear the table by 8.5 mm; they squeeze the cube's upper half -->
    <numeric name="grasp_yaw" data="1.5707963267948966"/>
    <numeric name="grasp_height" data="0.030"/>
  </custom>

  <default>
    <default class="arm">
      <joint damping="1" armature="0.1" frictionloss="0"/>
      <geom type="capsule" contype="2" conaffinity="5" condim="3" friction="0.8 0.02 0.001"
            material="grey" group="2"/>
      <general ctrllimited="true" forcelimited="true" biastype="affine" dyntype="none"
               gaintype="fixed"/>
      <default class="big">
        <general gainprm="4000" biasprm="0 -4000 -400" forcerange="-150 150"/>
      </default>
      <default class="wrist">
        <joint armature="0.05"/>
        <general gainprm="800" biasprm="0 -800 -60" forcerange="-28 28"/>
      </default>
      <!-- the linkage's hinges: light armature (motor and gear inertia) keeps the light links
           stable at dt 4 ms; limits and couplings are stiff (8 ms at dt 4 ms) -->
      <default class="link">
        <joint type="hinge" damping="0.01" armature="0.002" solreflimit="0.008 1"
               solimplimit="0.95 0.99 0.001"/>
        <geom type="capsule" size="0.007" material="black"/>
        <default class="driver">
          <joint damping="2.0" armature="0.03" range="0 0.7162095"/>
        </default>
      </default>
      <default class="pad">
        <geom type="box" size="0.00375 0.015 0.02" condim="4" friction="1.5 0.02 0.002"
              priority="1" solref="0.005 1" solimp="0.95 0.99 0.001" material="pad"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="grey" rgba="0.72 0.74 0.78 1"/>
    <material name="blue" rgba="0.25 0.55 0.80 1"/>
    <material name="black" rgba="0.15 0.15 0.17 1"/>
    <material name="pad" rgba="0.35 0.35 0.38 1"/>
  </asset>

  <worldbody>
    <body name="base" childclass="arm">
      <inertial pos="0 0 0.03" mass="4" diaginertia="0.0061 0.0061 0.01"/>
      <geom name="base_geom" type="cylinder" size="0.075 0.03" pos="0 0 0.03"
            material="black"/>
      <body name="shoulder_link">
        <inertial pos="0 0 0.1" mass="3.761" diaginertia="0.0103 0.0103 0.0067"/>
        <joint name="shoulder_pan" axis="0 0 1" range="-6.2832 6.2832"/>
        <geom name="shoulder_geom" type="cylinder" size="0.06 0.055" pos="0 0 0.115"
              material="blue"/>
        <body name="upper_arm_link" pos="0 0 0.1625" quat="0.70710678 0.70710678 0 0">
          <inertial pos="-0.2125 0 0.138" mass="8.058" diaginertia="0.0151 0.1339 0.1339"/>
          <joint name="shoulder_lift" axis="0 0 1" range="-6.2832 6.2832"/>
          <geom name="shoulder_joint_geom" type="cylinder" size="0.06 0.07" pos="0 0 0.07"
                material="blue"/>
          <geom name="upper_arm_geom" size="0.054" fromto="-0.06 0 0.138 -0.37 0 0.138"/>
          <body name="forearm_link" pos="-0.425 0 0">
            <inertial pos="-0.196 0 0.007" mass="2.846" diaginertia="0.0040 0.0400 0.0400"/>
            <joint name="elbow" axis="0 0 1" range="-3.1416 3.1416"/>
            <geom name="elbow_geom" type="cylinder" size="0.055 0.072" pos="0 0 0.075"
                  material="blue"/>
            <geom name="forearm_geom" size="0.04" fromto="-0.05 0 0.007 -0.345 0 0.007"/>
            <body name="wrist_1_link" pos="-0.3922 0 0">
              <inertial pos="0 0 0.127" mass="1.37" diaginertia="0.0025 0.0025 0.0022"/>
              <joint name="wrist_1" class="wrist" axis="0 0 1" range="-6.2832 6.2832"/>
              <geom name="wrist_1_geom" type="cylinder" size="0.045 0.06" pos="0 0 0.073"
                    material="blue"/>
              <body name="wrist_2_link" pos="0 0 0.1333" quat="0.70710678 0.70710678 0 0">
                <inertial pos="0 0 0.1" mass="1.3" diaginertia="0.0022 0.0022 0.0021"/>
                <joint name="wrist_2" class="wrist" axis="0 0 1"
                       range="-6.2832 6.2832"/>
                <geom name="wrist_2_geom" type="cylinder" size="0.045 0.05" pos="0 0 0.05"
                      material="blue"/>
                <body name="wrist_3_link" pos="0 0 0.0997" quat="0.70710678 -0.70710678 0 0">
                  <inertial pos="0 0 0.08" mass="0.365" diaginertia="0.0003 0.0003 0.0003"/>
                  <joint name="wrist_3" class="wrist" axis="0 0 1"
                         range="-6.2832 6.2832"/>
                  <geom name="wrist_3_geom" type="cylinder" size="0.045 0.04" pos="0 0 0.05"
                        material="grey"/>
                  <!-- flange at z 0.0996: the 2F-140 hangs from it along +z; +x is the left
                       finger's side -->
                  <body name="gripper_base" pos="0 0 0.0996">
                    <inertial pos="0 0 0.06" mass="0.74" diaginertia="0.0018 0.0012 0.0012"/>
                    <geom name="coupling_geom" type="cylinder" size="0.038 0.009"
                          pos="0 0 0.009" material="black"/>
                    <!-- the housing: one 90 mm box that holds the drivers' pivots at +-40 mm
                         (pivots at +-80 mm needed a 174 mm bar across it, which met COBOTTA's
                         jogged link 5 when placing at P9 under docs/reliability.md's pushes) -->
                    <geom name="palm_geom" type="box" size="0.045 0.032 0.048"
                          pos="0 0 0.066" material="grey"/>
                    <!-- a view of the fingers (docs/figures/gripper_2f140.png): from -y, 30
                         degrees down the approach axis, the palm up, the left finger on the
                         image's right -->
                    <camera name="gripper_side" pos="0 -0.364 -0.04" xyaxes="-1 0 0 0 0.5 -0.866"/>
                    <!-- the pads' centre when closed -->
                    <site name="tcp" pos="0 0 0.2113939" size="0.006" rgba="1 0.2 0.2 1"
                          group="3"/>
                    <!-- left finger (driver; coupler with the fingertip), drawn at the rest opening -->
                    <body name="driver_left" pos="0.04 0 0.071">
                      <inertial pos="-0.005 0 0.0497494" mass="0.06" diaginertia="5e-5 5e-5 4e-6"/>
                      <joint name="driver_left" class="driver" axis="0 -1 0" ref="0.5116843"/>
                      <geom name="driver_left_geom" class="link" fromto="0 0 0 -0.01 0 0.0994987"/>
                      <body name="coupler_left" pos="-0.01 0 0.0994987">
                        <inertial pos="-0.004 0 0.03" mass="0.07" diaginertia="2.5e-5 2.5e-5 5e-6"/>
                        <joint name="coupler_left" class="link" axis="0 1 0" ref="0.5116843"/>
                        <geom name="coupler_left_plate" class="link" type="box"
                              size="0.004 0.014 0.0125" pos="-0.002 0 0.0125"/>
                        <geom name="pad_left" class="pad" pos="-0.00625 0 0.045"/>
                      </body>
                    </body>
                    <!-- right finger, drawn at the rest opening -->
                    <body name="driver_right" pos="-0.04 0 0.071">
                      <inertial pos="0.005 0 0.0497494" mass="0.06" diaginertia="5e-5 5e-5 4e-6"/>
                      <joint name="driver_right" class="driver" axis="0 1 0" ref="0.5116843"/>
                      <geom name="driver_right_geom" class="link" fromto="0 0 0 0.01 0 0.0994987"/>
                      <body name="coupler_right" pos="0.01 0 0.0994987">
                        <inertial pos="0.004 0 0.03" mass="0.07" diaginertia="2.5e-5 2.5e-5 5e-6"/>
                        <joint name="coupler_right" class="link" axis="0 -1 0" ref="0.5116843"/>
                        <geom name="coupler_right_plate" class="link" type="box"
                              size="0.004 0.014 0.0125" pos="0.002 0 0.0125"/>
                        <geom name="pad_right" class="pad" pos="0.00625 0 0.045"/>
                      </body>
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
    <!-- the parallelograms: each coupler's hinge at its driver's angle (both read phi; the
         relation is between deviations from qpos0, where both are at the rest opening), so that the
         fingertip stays parallel to the palm -->
    <joint name="parallel_left" joint1="coupler_left" joint2="driver_left" polycoef="0 1 0 0 0"
           solref="0.008 1" solimp="0.95 0.99 0.001"/>
    <joint name="parallel_right" joint1="coupler_right" joint2="driver_right"
           polycoef="0 1 0 0 0" solref="0.008 1" solimp="0.95 0.99 0.001"/>
    <!-- the fingers move together, as the real one's drive does -->
    <joint name="driver_mirror" joint1="driver_right" joint2="driver_left" polycoef="0 1 0 0 0"
           solref="0.008 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <general name="shoulder_pan_servo" class="big" joint="shoulder_pan"
             ctrlrange="-6.2832 6.2832"/>
    <general name="shoulder_lift_servo" class="big" joint="shoulder_lift"
             ctrlrange="-6.2832 6.2832"/>
    <general name="elbow_servo" class="big" joint="elbow"
             ctrlrange="-3.1416 3.1416"/>
    <general name="wrist_1_servo" class="wrist" joint="wrist_1"
             ctrlrange="-6.2832 6.2832"/>
    <general name="wrist_2_servo" class="wrist" joint="wrist_2"
             ctrlrange="-6.2832 6.2832"/>
    <general name="wrist_3_servo" class="wrist" joint="wrist_3"
             ctrlrange="-6.2832 6.2832"/>
    <!-- kp 100 N m/rad: saturated (7.8 N m) 0.078 rad before its target, so closing on anything
         wider than about 15 mm squeezes with the full force -->
    <general name="gripper" class="arm" joint="driver_left" ctrlrange="0 0.7162095"
             gainprm="100" biasprm="0 -100 -1.8" forcerange="-7.8 7.8"/>
  </actuator>
</mujoco>
