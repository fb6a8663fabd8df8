# Sources of the motion module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
