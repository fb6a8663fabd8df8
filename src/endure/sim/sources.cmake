# Sources of the sim module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
