# Sources of the io module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
