# Sources of the world module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  world/faults.cpp
  world/invariants.cpp
  world/transitions.cpp
  world/world_state.cpp
)
