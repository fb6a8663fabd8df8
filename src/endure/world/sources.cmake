# Sources of the world module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
