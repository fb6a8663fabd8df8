# Sources of the metrics module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
