ecaif_add_test(ecaif_core_tests
  SOURCES
    fixture_test.cc
    learning_test.cc
    learning_planners_test.cc
    generative_model_test.cc
    planner_test.cc
    action_selection_test.cc
    inference_test.cc
    component_layout_test.cc
    layout/exchangeable_classes_test.cc
    layout/outcome_classes_test.cc
    layout_detection_test.cc
    maths_test.cc
    sophisticated_test.cc
    sophisticated_in_depth_test.cc
  LIBS ecaif_core ecaif_io)
