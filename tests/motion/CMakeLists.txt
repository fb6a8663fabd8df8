endure_add_test(motion robotarium_test.cpp path_planner_test.cpp shape_tests_test.cpp model_test.cpp)
