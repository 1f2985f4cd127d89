<mujoco>
  <worldbody>
    <geom type="box" size="0.1 0.1"/>
    <body name="b"><joint type="hinge" range="0 1"/></bodie>
  </worldbody>
</mujoco>
