endure_add_test(env
  foraging_env_test.cpp
)
