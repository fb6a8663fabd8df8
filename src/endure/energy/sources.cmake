# Sources of the energy module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  energy/energy.cpp
  energy/budget.cpp
)
