<!-- A robot file with a keyframe, which the cell assembler refuses (keyframes are whole-model). -->
<mujoco model="keyframe_arm">
  <compiler angle="radian"/>
  <worldbody>
    <body name="base">
      <joint name="hinge" axis="0 0 1"/>
      <geom type="sphere" size="0.02" mass="1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0"/>
  </keyframe>
</mujoco>
