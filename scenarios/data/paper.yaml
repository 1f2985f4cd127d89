# The EC-AIF paper's cell and scenarios (Esaki et al., "Environment-Centric Active Inference").
# Every fact of the cell lives here: grid points, the table, where each robot stands, reach sets,
# postures and their keep-outs, the object and where it starts, targets and events. The MuJoCo
# cell is assembled from this file (docs/models.md); `scene` adds only what is not the cell
# (physics options, lights, floor). Paths are relative to this file. Lengths in metres, in the
# world frame (z up, table top at grid.table_z).
format: ecaif-scenario/1
name: paper
scene: ../../models/scene.xml

grid:
  table_z: 0.0          # m, height of the table top
  tolerance: 0.03       # m, a position within this distance (in x-y) of a point is at that point
  # m: an object that a fault left between points is seen at its nearest point within this
  # distance and grasped where it lies; farther from every point (or off the table) it is lost.
  # 0.14 covers the table between the points both arms reach (CO to P5 is 0.26 apart).
  recovery_radius: 0.14
  # m: the table top (its centre and extent in x-y) under the grid and the UR5e's base
  table: {center: [-0.12, 0.10], size: [1.2, 0.9]}
  # 5 columns x 3 rows, in grid order; the order is the `where` index order of the models.
  points:
    - {name: P1,  xy: [-0.40,  0.10]}
    - {name: P2,  alias: UO,  xy: [-0.24,  0.10]}
    - {name: P3,  alias: Int, xy: [-0.08,  0.10]}
    - {name: P4,  alias: CO,  xy: [ 0.04,  0.10]}
    - {name: P5,  xy: [ 0.30,  0.10]}
    - {name: P6,  xy: [-0.48,  0.00]}
    - {name: P7,  xy: [-0.36,  0.00]}
    - {name: P8,  xy: [-0.24,  0.00]}
    - {name: P9,  xy: [-0.06,  0.00]}
    - {name: P10, xy: [ 0.30,  0.00]}
    - {name: P11, xy: [-0.48, -0.12]}
    - {name: P12, xy: [-0.36, -0.12]}
    - {name: P13, xy: [-0.24, -0.12]}
    - {name: P14, xy: [-0.06, -0.12]}
    - {name: P15, xy: [ 0.30, -0.12]}

robots:                 # the controlled whats, in action order
  - name: UR5e
    home: UO
    model: ../../models/ur5e_2f140.xml # MJCF of the arm and its Robotiq 2F-140 linkage gripper
                                       # (the slide fingers: scenarios/grippers/paper_slide.yaml);
                                       # its names get the prefix ur5e_
    base: {xyz: [-0.40, 0.40, 0.0], rpy: [0, 0, 0]}   # m, rad: pose of the arm's base in W
    # configured safety zone: the UR5e tool may not go to x > x_max (m, world frame); it is
    # what keeps CO, P5, P10 and P15 out of UR5e's reach set (the arm could touch them)
    safety_zone: {x_max: 0.01}
    reach: [P1, UO, Int, P6, P7, P8, P9, P11, P12, P13, P14]
    postures:
      # rad, joints ur5e_shoulder_pan..ur5e_wrist_3: tcp 0.25 m above UO, top-down
      - {name: rest, q: [1.6579, -2.0057, 2.0015, -1.5666, -1.5708, 1.6575]}
    posture: rest
  - name: COBOTTA
    home: CO
    model: ../../models/cobotta.xml
    base: {xyz: [0.14, -0.06, 0.0], rpy: [0, 0, 1.5708]}  # m, rad: pose of the arm's base in W
    reach: [Int, CO, P5, P9, P10, P14, P15]
    postures:
      # rad, joints cobotta_j1..cobotta_j6: tcp 0.12 m above CO, top-down
      - {name: away, q: [0.7967, 0.1831, 1.9873, 0.0, 0.9712, 0.7971]}
      # resting toward P14, COBOTTA's arm occupies the space above P14: UR5e cannot go there
      # tcp 0.13 m above P14, top-down
      - {name: toward_P14, face: P14, keep_out: {UR5e: [P14]},
         q: [2.0770, 0.2679, 1.8188, 0.0, 1.0548, -1.0642]}
    posture: away

objects:                # the non-controlled whats: a 20 mm, 30 g red cube
  - {name: object, start: P7, size: [0.02, 0.02, 0.02], mass: 0.03, rgba: [0.85, 0.12, 0.10, 1]}

# Agent settings shared by every controller. pymdp's agent defaults with policy_len 4 reproduce
# the paper (S1b needs four moves: with policy_len 3 or less no policy reaches P5).
agent:
  policy_len: 4         # planning horizon, timesteps
  gamma: 16.0           # policy precision
  alpha: 16.0           # action precision (stochastic selection)
  selection: deterministic   # deterministic | stochastic
  planner: tree         # tree | enumerate (same numbers; enumerate is pymdp's reference)
  use_utility: true
  use_states_info_gain: true
  a_noise: 0.0          # observation noise of the identity A, in [0, 1)
  c_value: 1.0          # log-preference on the target point of the object

seed: 0                 # first episode's seed; --seeds N runs seed .. seed + N - 1

# The paper's cases. T is the timestep limit (tau = 0 .. T-1); an event `at: k` fires before the
# decisions of timestep k (k >= 1: "after the first timestep" is at: 1).
cases:
  - name: S1a
    description: target change, target P12 (reachable by UR5e alone)
    target: P12
    T: 10
    success_tolerance: 0.02   # m
  - name: S1b
    description: target change, target P5 (reachable only by COBOTTA, via a handover)
    target: P5
    T: 10
    success_tolerance: 0.02
  - name: S1c
    description: target P12, changed to P5 after the first timestep
    target: P12
    events:
      - {at: 1, set_target: P5}
    T: 10
    success_tolerance: 0.02
  - name: S2a
    description: other robot's orientation, target P14, COBOTTA faces away
    target: P14
    postures: {COBOTTA: away}
    T: 10
    success_tolerance: 0.02
  - name: S2b
    description: target P14, COBOTTA rests toward P14, so UR5e cannot reach P14 without contact
    target: P14
    postures: {COBOTTA: toward_P14}
    T: 10
    success_tolerance: 0.02
  - name: S2c
    description: target P14, COBOTTA turns toward P14 after the first timestep
    target: P14
    postures: {COBOTTA: away}
    events:
      - {at: 1, set_posture: {robot: COBOTTA, posture: toward_P14}}
    T: 10
    success_tolerance: 0.02
