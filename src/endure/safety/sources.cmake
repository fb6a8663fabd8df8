# Sources of the safety module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
