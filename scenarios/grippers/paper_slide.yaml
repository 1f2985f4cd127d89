# The paper's cell with the UR5e carrying two slide fingers (models/ur5e.xml: two prismatic
# fingers mirrored by a joint coupling, one servo, 140 mm stroke, the pads level with the tool
# site) instead of paper.yaml's Robotiq 2F-140 linkage gripper. Everything else, reach sets
# included, is paper.yaml's; `ecaif run` on MuJoCo checks the reach against physics.
# Outside scenarios/data on purpose: the main job (`ecaif bench`, bench/expected.yaml) runs every
# file there, and this variant is not part of the paper's suite.
format: ecaif-scenario/1
extends: ../data/paper.yaml
name: paper_slide
description: the paper's cell, the UR5e with two slide fingers

robots:
  UR5e: {model: ../../models/ur5e.xml}
