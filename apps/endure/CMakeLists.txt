# The endure command-line tool: arguments -> library calls -> exit code.
# Each subcommand lives in its own cmd_<name>.cpp, listed here explicitly.
add_executable(endure_cli
  cli_common.cpp
  cmd_analyze.cpp
  cmd_bench.cpp
  cmd_plot.cpp
  cmd_policies.cpp
  cmd_render.cpp
  cmd_reproduce.cpp
  cmd_run.cpp
  cmd_sweep.cpp
  cmd_trace.cpp
  cmd_view.cpp
  figures.cpp
  main.cpp
)
set_target_properties(endure_cli PROPERTIES OUTPUT_NAME endure)
target_link_libraries(endure_cli PRIVATE endure CLI11::CLI11 nlohmann_json::nlohmann_json)
# `endure plot` runs the Python package with the interpreter it was built for.
if(ENDURE_BUILD_PYTHON)
  target_compile_definitions(endure_cli PRIVATE
    ENDURE_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}"
    ENDURE_PYTHON_PACKAGE_ROOT="${CMAKE_BINARY_DIR}/python")
endif()
install(TARGETS endure_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
