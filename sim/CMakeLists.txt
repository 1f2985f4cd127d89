# ecaif_sim: the MuJoCo world, IK and motion planning; never includes core/.
add_library(ecaif_sim
  arm.cc
  attached_object.cc
  cell.cc
  collision.cc
  ik.cc
  motion_planner.cc
  ompl/rrt_connect_planner.cc
  observer.cc
  render.cc
  robot_model.cc
  simulation.cc
  skills.cc
)
add_library(ecaif::sim ALIAS ecaif_sim)
target_link_libraries(ecaif_sim
  PUBLIC mujoco::mujoco Eigen3::Eigen ecaif_options
  PRIVATE ecaif_ompl tinyxml2::tinyxml2 Threads::Threads PNG::PNG $<$<BOOL:${ECAIF_WITH_OSMESA}>:ecaif_osmesa>)

if(ECAIF_BUILD_BENCHMARKS)
  # median planning time per move and IK time per pose in models/scene.xml
  # (the paper's cell is built through scenarios/, which a benchmark executable may link)
  add_executable(ecaif_planning_benchmark bench/planning_benchmark.cc)
  target_link_libraries(ecaif_planning_benchmark PRIVATE ecaif::sim ecaif_scenarios ecaif_options
                        benchmark::benchmark)
  # steps per second of models/scene.xml in the harness vs mujoco-testspeed; planning per move
  add_executable(ecaif_physics_benchmark bench/physics_benchmark.cc)
  target_link_libraries(ecaif_physics_benchmark PRIVATE ecaif::sim ecaif_scenarios ecaif_options
                        benchmark::benchmark)
endif()
