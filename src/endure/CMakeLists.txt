# The endure library. Each module lists its own sources in <module>/sources.cmake (explicitly,
# never globbed); modules only include modules above them in docs/architecture.md.
set(ENDURE_SOURCES "")
foreach(module core scenario world motion safety energy comms policy sim metrics io experiments)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake OPTIONAL)
endforeach()

add_library(endure STATIC ${ENDURE_SOURCES})
target_include_directories(endure PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(endure PUBLIC endure_options fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_definitions(endure PRIVATE ENDURE_VERSION="${PROJECT_VERSION}"
  ENDURE_GIT_DESCRIBE="${ENDURE_GIT_DESCRIBE}")
# Boost.Math (header-only) gives the Student-t distribution of experiments/stats.cpp.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(endure PRIVATE Boost::headers)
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
