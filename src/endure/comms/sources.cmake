# Sources of the comms module, listed explicitly.
list(APPEND ENDURE_SOURCES
  comms/comm_graph.cpp
)
