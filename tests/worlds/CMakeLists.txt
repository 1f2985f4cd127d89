# Tests of ecaif_worlds (worlds/), mirroring its files.
# the symbolic world's rules and the one place that makes a world from a backend name
ecaif_add_test(ecaif_worlds_tests SOURCES make_world_test.cc symbolic_world_test.cc
  LIBS ecaif_worlds)
# the MuJoCo world (physics, about 20 s of simulated motion)
ecaif_add_test(ecaif_mujoco_world_test SOURCES mujoco_world_test.cc LIBS ecaif_worlds LABELS sim)
# physics faults end the episode, not the batch (a broken scene, a few steps of physics)
ecaif_add_test(ecaif_physics_fault_test SOURCES physics_fault_test.cc
  LIBS ecaif_bench LABELS sim)
# injected faults in the MuJoCo world (slips, disturbances, planner limits; a few s of physics)
ecaif_add_test(ecaif_mujoco_faults_test SOURCES mujoco_faults_test.cc LIBS ecaif_worlds
  LABELS sim)
# reach against physics (worlds/reach.h): a pick at every point of the paper's cell, a few s
ecaif_add_test(ecaif_reach_test SOURCES reach_test.cc LIBS ecaif_worlds LABELS sim)
# the camera observer in the MuJoCo world (renders through OSMesa; a pick and a carry of physics)
ecaif_add_test(ecaif_camera_world_test SOURCES camera_world_test.cc LIBS ecaif_worlds
  LABELS sim)
# the skills, the 2F-140 gripper and the camera observer in the paper's cell (tests/worlds/
# paper_cell.h: assembled from the scenario as the MuJoCo world assembles it)
ecaif_add_test(ecaif_skills_test SOURCES skills_test.cc LIBS ecaif_worlds LABELS sim)
ecaif_add_test(ecaif_gripper_2f140_test SOURCES gripper_2f140_test.cc LIBS ecaif_worlds LABELS sim)
ecaif_add_test(ecaif_camera_observer_test SOURCES camera_image_test.cc camera_observer_test.cc
  LIBS ecaif_worlds LABELS sim)
