# Sources of the policy module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  policy/greedy_baseline.cpp
  policy/registry.cpp
)
