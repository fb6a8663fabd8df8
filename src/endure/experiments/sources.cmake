# Sources of the experiments module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
