endure_add_test(comms
  comm_graph_test.cpp
  message_network_test.cpp
)
