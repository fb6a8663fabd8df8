endure_add_test(motion robotarium_test.cpp)
