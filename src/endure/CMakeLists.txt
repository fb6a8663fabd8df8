# The endure library. Each module lists its own sources in <module>/sources.cmake (explicitly,
# never globbed); modules only include modules above them in docs/architecture.md.
set(ENDURE_SOURCES "")
foreach(module core scenario world motion safety energy comms policy sim metrics env io experiments)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake OPTIONAL)
endforeach()

add_library(endure STATIC ${ENDURE_SOURCES})
add_library(endure::endure ALIAS endure)
target_include_directories(endure PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# endure_options (warnings, exact floating point) applies to this build only; an installed
# package passes no compile options to the programs that use it.
target_link_libraries(endure PUBLIC $<BUILD_INTERFACE:endure_options> fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
# Only the file that reports the version sees it, so a new commit rebuilds one file, not all.
add_dependencies(endure endure_git_describe)
set_source_files_properties(metrics/run_metrics.cpp PROPERTIES
  COMPILE_DEFINITIONS "ENDURE_VERSION=\"${PROJECT_VERSION}\""
  INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated
  OBJECT_DEPENDS ${ENDURE_GIT_DESCRIBE_FILE})
# Boost.Math (header-only) gives the Student-t distribution of experiments/stats.cpp.
find_package(Boost 1.74 REQUIRED)
# Header-only, so nothing of it is linked: an installed package does not need it.
target_link_libraries(endure PRIVATE $<BUILD_INTERFACE:Boost::headers>)
# cairo draws frames and plots (io/render.cpp); only the library links it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(endure PRIVATE PkgConfig::CAIRO)
# The Python module links the library into a shared object, so it must be position-independent;
# no semantic interposition keeps calls inside the library as inlinable as in an executable.
if(ENDURE_BUILD_PYTHON)
  set_target_properties(endure PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(endure PRIVATE -fno-semantic-interposition)
endif()

# `cmake --install`: the library, its public headers and the CMake package endure::endure
# (find_package(endure)). The library is static, so its private dependencies are found again by
# endureConfig.cmake.
include(CMakePackageConfigHelpers)
install(TARGETS endure EXPORT endureTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/endure
  FILES_MATCHING PATTERN "*.hpp" PATTERN "*.inl")
install(EXPORT endureTargets NAMESPACE endure:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/endure)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/endureConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/endureConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/endure)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/endureConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/endureConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/endureConfigVersion.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/endure)
