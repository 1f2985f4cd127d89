# The paper's cell (paper.yaml: the same grid, robots, reach, postures and object) with cases the
# paper does not run: other starts and targets, a reverse handover, a start only COBOTTA reaches
# while it rests toward P14, and a target that moves while the object is being handed over.
# Every case is checked on MuJoCo against the symbolic semantics (tests/bench/batch_test.cc).
format: ecaif-scenario/1
extends: paper.yaml
name: paper_variations
description: the paper's cell with other starts, targets, postures and events

cases:
  - name: V1
    description: start P6, target P10 (a handover from the far left to COBOTTA's side)
    starts: {object: P6}
    target: P10
    T: 10
    success_tolerance: 0.02
  - name: V2
    description: start P10, target P15 (COBOTTA alone)
    starts: {object: P10}
    target: P15
    T: 10
    success_tolerance: 0.02
  - name: V3
    description: start P5, target P12 (a reverse handover, COBOTTA to UR5e)
    starts: {object: P5}
    target: P12
    T: 10
    success_tolerance: 0.02
  - name: V4
    description: start P15, target P11, COBOTTA resting toward P14 (P14 closed to UR5e)
    starts: {object: P15}
    target: P11
    postures: {COBOTTA: toward_P14}
    T: 10
    success_tolerance: 0.02
  - name: V5
    description: start P7, target P5, changed to P13 while COBOTTA holds the object
    target: P5
    events:
      - {at: 3, set_target: P13}
    T: 12
    success_tolerance: 0.02
  - name: V6
    description: start P9 (reached by both), target P1; COBOTTA turns toward P14 mid-carry
    starts: {object: P9}
    target: P1
    events:
      - {at: 1, set_posture: {robot: COBOTTA, posture: toward_P14}}
    T: 10
    success_tolerance: 0.02
