# Sources of the env module (learning environments), listed explicitly.
list(APPEND ENDURE_SOURCES
  env/foraging_env.cpp
)
