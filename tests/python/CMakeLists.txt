# The Python package's pytest suites, one ctest test per file, run by the interpreter the module
# was built for with the build tree's package root first on its path. No bytecode or pytest
# cache is written into the source tree; pytest's tmp_path holds everything a test writes.
set(ENDURE_PYTHON_TESTS
  test_run.py
  test_simulation.py
  test_recording.py
  test_sweep.py
  test_examples.py
  test_plot.py
  test_suite_report.py
  test_install.py
  test_env.py
  test_policy.py
  test_rps.py
  test_rps_v1.py
  test_rps_scripts.py
)
foreach(suite ${ENDURE_PYTHON_TESTS})
  get_filename_component(name ${suite} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/${suite})
  set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;ENDURE_CLI=$<TARGET_FILE:endure_cli>;ENDURE_SOURCE_DIR=${CMAKE_SOURCE_DIR};ENDURE_BUILD_DIR=${CMAKE_BINARY_DIR};MPLBACKEND=Agg")
endforeach()
