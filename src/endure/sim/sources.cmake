# Sources of the sim module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  sim/simulation.cpp
  sim/trace.cpp
)
