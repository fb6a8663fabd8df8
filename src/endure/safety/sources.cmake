# Sources of the safety module, listed explicitly.
list(APPEND ENDURE_SOURCES
  safety/qp_solver.cpp
  safety/barrier.cpp
  safety/barrier_rows.cpp
  safety/energy_sufficiency.cpp
)
