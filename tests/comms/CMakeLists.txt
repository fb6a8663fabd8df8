endure_add_test(comms
  comm_graph_test.cpp
  gossip_test.cpp
)
