# Sources of the safety module, listed explicitly.
list(APPEND ENDURE_SOURCES
  safety/qp_solver.cpp
  safety/barrier.cpp
  safety/energy_sufficiency.cpp
)
