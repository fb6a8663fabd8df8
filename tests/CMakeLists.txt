# One GoogleTest executable per module, mirroring src/endure/<module>/. Each tests/<module>/
# CMakeLists.txt calls endure_add_test(<module> <sources...>) with its sources listed explicitly.
include(GoogleTest)

function(endure_add_test module)
  add_executable(test_${module} ${ARGN})
  target_link_libraries(test_${module} PRIVATE endure GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
  target_include_directories(test_${module} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(test_${module} PRIVATE
    ENDURE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ENDURE_CLI="$<TARGET_FILE:endure_cli>")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()

foreach(module core scenario world motion safety energy comms policy sim metrics env io experiments cli viewer install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(ENDURE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
