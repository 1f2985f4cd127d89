<!-- A one-joint arm whose base body has a pose of its own (tests/sim/cell_test.cc): the cell
     assembler composes it with the robot's placement. -->
<mujoco model="posed_arm">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="base" pos="0.1 0 0.05" euler="0 0 1.5707963267948966">
      <geom name="base_geom" type="box" size="0.02 0.02 0.02" mass="1"/>
      <body name="link" pos="0 0 0.05">
        <joint name="hinge" axis="0 0 1" range="-1 1"/>
        <geom name="link_geom" type="capsule" size="0.01" fromto="0 0 0 0.1 0 0" mass="0.1"/>
        <site name="tcp" pos="0.1 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
