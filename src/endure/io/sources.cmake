# Sources of the io module, listed explicitly.
list(APPEND ENDURE_SOURCES
  io/run_output.cpp
  io/budget_json.cpp
  io/timeseries.cpp
  io/trace_input.cpp
  io/atomic_file.cpp
  io/staged_folder.cpp
  io/temp_cleanup.cpp
  io/input_file.cpp
  io/scenario_toml.cpp
  io/scenario_toml_set.cpp
  io/scenario_toml_writer.cpp
  io/toml_limits.cpp
  io/recording.cpp
  io/recording_reader.cpp
  io/render.cpp
  io/render_video.cpp
  io/replay_html.cpp
)

# The replay viewer page is kept as a plain HTML file and compiled in as a raw string literal;
# editing it re-runs CMake (CMAKE_CONFIGURE_DEPENDS), which regenerates the source.
set(ENDURE_VIEWER_HTML ${CMAKE_CURRENT_SOURCE_DIR}/io/viewer/viewer.html)
file(READ ${ENDURE_VIEWER_HTML} ENDURE_VIEWER_TEXT)
string(FIND "${ENDURE_VIEWER_TEXT}" ")endure_viewer\"" ENDURE_VIEWER_DELIMITER_AT)
if(NOT ENDURE_VIEWER_DELIMITER_AT EQUAL -1)
  message(FATAL_ERROR "io/viewer/viewer.html must not contain the raw-string delimiter )endure_viewer\"")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ENDURE_VIEWER_HTML})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/io/viewer/viewer_html.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/io/viewer_html.cpp @ONLY)
list(APPEND ENDURE_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/io/viewer_html.cpp)
