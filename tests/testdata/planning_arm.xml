<!-- A 6-DoF arm of capsules with a two-pad hand, on a table, with a wall to plan around, a
     full-height splitter wall (disabled in most tests by clearing its contype/conaffinity) and a
     free 5 cm cube. For the IK and motion-planner tests of ecaif::sim. -->
<mujoco model="planning_arm">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>

  <default>
    <geom contype="1" conaffinity="1" rgba="0.7 0.7 0.7 1"/>
    <joint damping="1"/>
  </default>

  <worldbody>
    <geom name="table" type="box" pos="0 0 -0.02" size="0.9 0.9 0.02" rgba="0.6 0.5 0.4 1"/>
    <geom name="wall" type="box" pos="0.4 0 0.2" size="0.15 0.02 0.2" rgba="0.8 0.2 0.2 1"/>
    <geom name="splitter" type="box" pos="0.9 0 0.5" size="0.8 0.01 0.5" rgba="0.2 0.2 0.8 0.3"/>

    <body name="base" pos="0 0 0">
      <geom name="base_geom" type="cylinder" pos="0 0 0.05" size="0.06 0.05"/>
      <body name="link1" pos="0 0 0.1">
        <joint name="j1" type="hinge" axis="0 0 1" range="-3 3"/>
        <geom name="link1_geom" type="capsule" fromto="0 0 0.01 0 0 0.02" size="0.045"/>
        <body name="link2" pos="0 0 0.02">
          <joint name="j2" type="hinge" axis="0 1 0" range="-2.5 2.5"/>
          <geom name="link2_geom" type="capsule" fromto="0 0 0.06 0 0 0.35" size="0.04"/>
          <body name="link3" pos="0 0 0.35">
            <joint name="j3" type="hinge" axis="0 1 0" range="-2.6 2.6"/>
            <geom name="link3_geom" type="capsule" fromto="0 0 0.05 0 0 0.26" size="0.035"/>
            <body name="link4" pos="0 0 0.3">
              <joint name="j4" type="hinge" axis="0 0 1" range="-3 3"/>
              <geom name="link4_geom" type="capsule" fromto="0 0 0.03 0 0 0.06" size="0.03"/>
              <body name="link5" pos="0 0 0.06">
                <joint name="j5" type="hinge" axis="0 1 0" range="-2.5 2.5"/>
                <geom name="link5_geom" type="capsule" fromto="0 0 0.035 0 0 0.06" size="0.03"/>
                <body name="hand" pos="0 0 0.06">
                  <joint name="j6" type="hinge" axis="0 0 1" range="-3 3"/>
                  <geom name="palm" type="box" pos="0 0 0.025" size="0.02 0.05 0.015"/>
                  <geom name="pad_left" type="box" pos="0 0.028 0.075" size="0.01 0.005 0.025"/>
                  <geom name="pad_right" type="box" pos="0 -0.028 0.075" size="0.01 0.005 0.025"/>
                  <site name="tcp" pos="0 0 0.085" size="0.005"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <body name="object" pos="0.4 -0.3 0.025">
      <joint name="object_free" type="free"/>
      <geom name="object_geom" type="box" size="0.025 0.025 0.025" mass="0.05" rgba="0.1 0.7 0.1 1"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base" body2="link1"/>
  </contact>
</mujoco>
