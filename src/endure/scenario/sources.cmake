# Sources of the scenario module, listed explicitly.
list(APPEND ENDURE_SOURCES
  scenario/paper.cpp
  scenario/scaled.cpp
  scenario/validate.cpp
  scenario/validate_robots.cpp
  scenario/scenario.cpp
)
