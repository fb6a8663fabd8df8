# Sources of the energy module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
