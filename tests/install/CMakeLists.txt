# The installed package: `cmake --install` into a temporary prefix, then examples/custom_policy
# configured, built and run against it, as a program outside the repository would be. The
# example gets this build's compiler and linker flags, so a sanitizer build links its runtime.
add_test(NAME install.custom_policy_example
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DEXAMPLE_DIR=${CMAKE_SOURCE_DIR}/examples/custom_policy
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/custom_policy_example
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_example.cmake)
set_tests_properties(install.custom_policy_example PROPERTIES LABELS install TIMEOUT 600)
