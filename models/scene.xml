<!-- What surrounds the EC-AIF cell: the compiler and physics options, the renderer's buffers,
     lights, the floor, and the classes of the parts the cell assembler adds from the scenario
     (sim/cell.h): `cell_table` (the table under the grid), `cell_object` (every object's box) and
     `cell_grid` (a marker site per grid point). The robots, the objects, the grid, the table's
     size and the cameras come from the scenario file (docs/models.md, "How a cell is
     assembled"). World frame: z up, table top at the scenario's grid.table_z. -->
<mujoco model="ecaif_scene">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.004" integrator="implicit" cone="elliptic" impratio="10"/>
  <size nconmax="200" njmax="600"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
  </visual>

  <default>
    <default class="cell_table">
      <geom material="cell_table" contype="1" conaffinity="7" friction="0.8 0.02 0.001"/>
    </default>
    <!-- collision bit 1 (with the table, the arms and other objects); pads grip it by condim 4 -->
    <default class="cell_object">
      <geom contype="1" conaffinity="7" condim="4" friction="1.0 0.02 0.002"/>
    </default>
    <default class="cell_grid">
      <site type="cylinder" size="0.012 0.0005" rgba="0.9 0.6 0.1 0.8" group="0"/>
    </default>
  </default>

  <asset>
    <texture name="cell_floor_tex" type="2d" builtin="checker" rgb1="0.32 0.34 0.36"
             rgb2="0.26 0.28 0.30" width="256" height="256"/>
    <material name="cell_floor" texture="cell_floor_tex" texrepeat="8 8"/>
    <material name="cell_table" rgba="0.62 0.50 0.36 1"/>
  </asset>

  <worldbody>
    <light name="cell_key" pos="0.2 -0.6 1.8" dir="-0.1 0.3 -1" diffuse="0.7 0.7 0.7"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="cell_fill" pos="-0.6 0.8 1.5" dir="0.3 -0.4 -1" diffuse="0.35 0.35 0.35"
           castshadow="false"/>
    <geom name="floor" type="plane" size="2 2 0.05" pos="0 0 -0.75" material="cell_floor"
          contype="1" conaffinity="7"/>
  </worldbody>
</mujoco>
