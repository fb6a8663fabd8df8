# The Python package endure: pure-Python modules in endure/ around the compiled extension
# endure._endure (the bindings in *.cpp). The build tree's build/python is a package root
# (PYTHONPATH=build/python); `cmake --install` puts the package in the interpreter's
# dist-packages (site-packages) under the install prefix.
pybind11_add_module(endure_python MODULE NO_EXTRAS
  bindings.cpp
  bind_recording.cpp
  bind_rps.cpp
  bind_rps_barrier.cpp
  bind_scenario.cpp
  bind_simulation.cpp
  bind_sweep.cpp
  bind_env.cpp
  bind_policy.cpp
)
set_target_properties(endure_python PROPERTIES OUTPUT_NAME _endure
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/endure)
target_link_libraries(endure_python PRIVATE endure nlohmann_json::nlohmann_json)
# The static library's symbols stay inside the extension.
target_link_options(endure_python PRIVATE -Wl,--exclude-libs,ALL)

set(ENDURE_PYTHON_FILES
  __init__.py
  _convert.py
  _policy.py
  _recording.py
  _rps_common.py
  _sweep.py
  env.py
  plot.py
  suite_report.py
  rps/__init__.py
  rps/robotarium.py
  rps/robotarium_abc.py
  rps/patch_creation/__init__.py
  rps/patch_creation/gternal_patch.py
  rps/utilities/__init__.py
  rps/utilities/barrier_certificates.py
  rps/utilities/controllers.py
  rps/utilities/graph.py
  rps/utilities/misc.py
  rps/utilities/sensors.py
  rps/utilities/transformations.py
  rps_v1/__init__.py
  rps_v1/robotarium.py
  rps_v1/robotarium_abc.py
  rps_v1/utilities/__init__.py
  rps_v1/utilities/barrier_certificates.py
  rps_v1/utilities/barrier_certificates2.py
  rps_v1/utilities/controllers.py
  rps_v1/utilities/graph.py
  rps_v1/utilities/misc.py
  rps_v1/utilities/transformations.py
)
foreach(file ${ENDURE_PYTHON_FILES})
  configure_file(endure/${file} ${CMAKE_BINARY_DIR}/python/endure/${file} COPYONLY)
endforeach()

# lib/python3.X/dist-packages on Debian (on its sys.path for /usr and /usr/local), else
# lib/python3.X/site-packages.
get_filename_component(_site_dir_name "${Python3_SITEARCH}" NAME)
set(ENDURE_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_site_dir_name}"
  CACHE STRING "Where `cmake --install` puts the endure package, relative to the prefix")
install(TARGETS endure_python LIBRARY DESTINATION ${ENDURE_PYTHON_INSTALL_DIR}/endure)
foreach(file ${ENDURE_PYTHON_FILES})
  get_filename_component(_dir ${file} DIRECTORY)
  install(FILES endure/${file} DESTINATION ${ENDURE_PYTHON_INSTALL_DIR}/endure/${_dir})
endforeach()
