# ecaif_sim: the MuJoCo world, IK and motion planning; never includes core/.
add_library(ecaif_sim
  arm.cc
  attached_object.cc
  camera_observer.cc
  cell.cc
  cell_mjcf.cc
  collision.cc
  ik.cc
  motion_planner.cc
  ompl/rrt_connect_planner.cc
  observer.cc
  render.cc
  robot_model.cc
  simulation.cc
  skill_motion.cc
  skills.cc
)
add_library(ecaif::sim ALIAS ecaif_sim)
target_link_libraries(ecaif_sim
  PUBLIC mujoco::mujoco Eigen3::Eigen ecaif_options
  PRIVATE ecaif_common ecaif_ompl tinyxml2::tinyxml2 Threads::Threads PNG::PNG $<$<BOOL:${ECAIF_WITH_OSMESA}>:ecaif_osmesa>)

