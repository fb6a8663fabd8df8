# Sources of the scenario module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
