endure_add_test(cli
  cli_test.cpp
  reliability_test.cpp
)
add_dependencies(test_cli endure_cli)
