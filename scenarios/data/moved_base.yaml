# The paper's cell with COBOTTA's base moved 6 cm to +x and 4 cm to -y: COBOTTA no longer
# reaches Int or P15, so a handover must go through P9 or P14, and its posture toward_P14 (the
# same joint angles, now from the moved base) no longer closes P14 to UR5e. The reach sets and
# keep-outs are filled from the physics of the assembled cell (reach: auto, keep_out: auto);
# `ecaif reach scenarios/data/moved_base.yaml` prints them.
format: ecaif-scenario/1
extends: paper.yaml
name: moved_base
description: the paper's cell with COBOTTA's base moved; reach and keep-outs from physics

robots:
  UR5e: {reach: auto}
  COBOTTA:
    base: {xyz: [0.20, -0.10, 0.0], rpy: [0, 0, 1.5708]}
    reach: auto
    postures: {toward_P14: {keep_out: auto}}

cases:
  - name: M1
    description: start P7, target P5 (the handover moves from Int to P9)
    target: P5
    T: 10
    success_tolerance: 0.02
  - name: M2
    description: start P10, target P12 (a reverse handover through P9)
    starts: {object: P10}
    target: P12
    T: 10
    success_tolerance: 0.02
  - name: M3
    description: start P7, target P14, COBOTTA resting toward P14 (which no longer blocks UR5e)
    target: P14
    postures: {COBOTTA: toward_P14}
    T: 10
    success_tolerance: 0.02
