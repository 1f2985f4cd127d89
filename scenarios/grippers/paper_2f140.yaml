# The paper's cell with the UR5e carrying the Robotiq 2F-140 linkage gripper
# (models/ur5e_2f140.xml: parallelogram fingers kept parallel by joint couplings, one servo, the
# links splayed outward fully open, the pads lowest mid-stroke). Since 2026-12-21 it is paper.yaml's
# own UR5e gripper, so this file gives the same cell; it is kept for the tests and commands that
# name it (the slide fingers: paper_slide.yaml). `ecaif run` on MuJoCo checks the reach against
# physics.
# Outside scenarios/data on purpose: the main job (`ecaif bench`, bench/expected.yaml) runs every
# file there, and this variant is not part of the paper's suite.
format: ecaif-scenario/1
extends: ../data/paper.yaml
name: paper_2f140
description: the paper's cell, the UR5e with the 2F-140 linkage gripper

robots:
  UR5e: {model: ../../models/ur5e_2f140.xml}
