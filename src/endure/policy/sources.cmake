# Sources of the policy module, listed explicitly.
list(APPEND ENDURE_SOURCES
)
