# ecaif_core: discrete active inference (pymdp numpy semantics). Eigen only.
add_library(ecaif_core
  action_selection.cc
  agent.cc
  component_layout.cc
  expected_free_energy.cc
  generative_model.cc
  inference.cc
  layout/contraction.cc
  layout/exchangeable_classes.cc
  layout/outcome_classes.cc
  layout/per_state.cc
  layout_detection.cc
  learning.cc
  learning_agent.cc
  maths.cc
  planner.cc
  planners/enumerate.cc
  planners/sophisticated.cc
  planners/sophisticated_common.cc
  planners/sophisticated_kernels.cc
  planners/sophisticated_reference.cc
  planners/tree.cc
  planners/tree_dense.cc
  planners/tree_memo.cc
  planners/tree_options.cc
  planners/tree_sparse.cc
  policies.cc
)
add_library(ecaif::core ALIAS ecaif_core)
target_link_libraries(ecaif_core PUBLIC Eigen3::Eigen PRIVATE ecaif_common ecaif_options)
target_include_directories(ecaif_core PUBLIC ${PROJECT_SOURCE_DIR})
