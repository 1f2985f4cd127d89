<!-- A physically broken copy of models/scene.xml for the physics-fault tests
     (tests/scenarios/physics_fault_test.cc): the same cell, plus a fixed tendon `faulty_pan_stop`
     limiting the UR5e's shoulder pan to [1.6, 1.7] rad around its rest angle 1.6579 with an
     absurd direct stiffness (solreflimit -1e12: 1e12 N m/rad, no damping; a negative solref is
     not clamped by MuJoCo's refsafe). At rest the limit is not active, so the cell loads and
     settles as usual; as soon as the UR5e turns its pan past the limit the integration of that
     stiffness (1e12 x dt^2 / inertia >> 1) diverges and MuJoCo reports a bad qacc. -->
<mujoco model="ecaif_cell">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.004" integrator="implicit" cone="elliptic" impratio="10"/>
  <size nconmax="200" njmax="600"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
  </visual>

  <include file="../../../models/ur5e.xml"/>
  <include file="../../../models/cobotta.xml"/>

  <custom>
    <!-- height of the tool site above the table top in a top-down grasp of the object, m -->
    <numeric name="ecaif_grasp_height" data="0.024"/>
  </custom>

  <default>
    <default class="cell_grid">
      <site type="cylinder" size="0.012 0.0005" rgba="0.9 0.6 0.1 0.8" group="0"/>
    </default>
  </default>

  <asset>
    <texture name="cell_floor_tex" type="2d" builtin="checker" rgb1="0.32 0.34 0.36"
             rgb2="0.26 0.28 0.30" width="256" height="256"/>
    <material name="cell_floor" texture="cell_floor_tex" texrepeat="8 8"/>
    <material name="cell_table" rgba="0.62 0.50 0.36 1"/>
    <material name="cell_object" rgba="0.85 0.12 0.10 1"/>
  </asset>

  <worldbody>
    <light name="cell_key" pos="0.2 -0.6 1.8" dir="-0.1 0.3 -1" diffuse="0.7 0.7 0.7"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="cell_fill" pos="-0.6 0.8 1.5" dir="0.3 -0.4 -1" diffuse="0.35 0.35 0.35"
           castshadow="false"/>
    <geom name="floor" type="plane" size="2 2 0.05" pos="0 0 -0.75" material="cell_floor"
          contype="1" conaffinity="7"/>
    <geom name="table" type="box" size="0.6 0.45 0.02" pos="-0.12 0.1 -0.02"
          material="cell_table" contype="1" conaffinity="7" friction="0.8 0.02 0.001"/>
    <camera name="overhead" pos="-0.08 0.05 1.45" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="front" pos="-0.10 -1.30 1.10" xyaxes="1 0 0 0 0.6 0.8" fovy="50"/>

    <site name="P1" class="cell_grid" pos="-0.4 0.1 0"/>
    <site name="P2" class="cell_grid" pos="-0.24 0.1 0"/>
    <site name="P3" class="cell_grid" pos="-0.08 0.1 0"/>
    <site name="P4" class="cell_grid" pos="0.04 0.1 0"/>
    <site name="P5" class="cell_grid" pos="0.3 0.1 0"/>
    <site name="P6" class="cell_grid" pos="-0.48 0 0"/>
    <site name="P7" class="cell_grid" pos="-0.36 0 0"/>
    <site name="P8" class="cell_grid" pos="-0.24 0 0"/>
    <site name="P9" class="cell_grid" pos="-0.06 0 0"/>
    <site name="P10" class="cell_grid" pos="0.3 0 0"/>
    <site name="P11" class="cell_grid" pos="-0.48 -0.12 0"/>
    <site name="P12" class="cell_grid" pos="-0.36 -0.12 0"/>
    <site name="P13" class="cell_grid" pos="-0.24 -0.12 0"/>
    <site name="P14" class="cell_grid" pos="-0.06 -0.12 0"/>
    <site name="P15" class="cell_grid" pos="0.3 -0.12 0"/>

    <body name="object" pos="-0.36 0 0.01">
      <freejoint name="object_free"/>
      <geom name="object_geom" type="box" size="0.01 0.01 0.01" mass="0.03"
            material="cell_object" contype="1" conaffinity="7" condim="4"
            friction="1.0 0.02 0.002"/>
    </body>
  </worldbody>
  <tendon>
    <fixed name="faulty_pan_stop" limited="true" range="1.6 1.7" solreflimit="-1e12 -0">
      <joint joint="ur5e_shoulder_pan" coef="1"/>
    </fixed>
  </tendon>
  <!-- both arms at rest: UR5e tcp 0.25 m above UO, COBOTTA tcp 0.12 m above CO, top-down, grippers open -->
  <keyframe>
    <key name="home"
         qpos="1.6579 -2.0057 2.0015 -1.5666 -1.5708 1.6575 0.025 0.025  0.7967 0.1831 1.9873 0 0.9712 0.7971 0.012 0.012  -0.36 0 0.01 1 0 0 0"
         ctrl="1.6579 -2.0057 2.0015 -1.5666 -1.5708 1.6575 0.025  0.7967 0.1831 1.9873 0 0.9712 0.7971 0.012"/>
  </keyframe>
  <!-- COBOTTA's rest posture turned toward P14: its tcp 0.13 m above P14 (the keep-out of UR5e) -->
  <keyframe>
    <key name="cobotta_toward_P14"
         qpos="1.6579 -2.0057 2.0015 -1.5666 -1.5708 1.6575 0.025 0.025  2.0770 0.2679 1.8188 0 1.0548 -1.0642 0.012 0.012  -0.36 0 0.01 1 0 0 0"
         ctrl="1.6579 -2.0057 2.0015 -1.5666 -1.5708 1.6575 0.025  2.0770 0.2679 1.8188 0 1.0548 -1.0642 0.012"/>
  </keyframe>
</mujoco>
