# Installs the build into WORK_DIR/prefix, builds EXAMPLE_DIR against it in WORK_DIR/build and
# runs the example; fails on any step's error or if the run does not report its policy.
file(REMOVE_RECURSE ${WORK_DIR})

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run_step("configure" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}"
  -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run_step("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run_step("run" ${WORK_DIR}/build/custom_policy)
message(STATUS "${step_output}")
foreach(expected "policy nearest-free" "treasures_delivered " "agent_decisions ")
  string(FIND "${step_output}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the example's output lacks \"${expected}\":\n${step_output}")
  endif()
endforeach()
string(REGEX MATCH "treasures_delivered ([0-9]+)" _ "${step_output}")
if(CMAKE_MATCH_1 EQUAL 0)
  message(FATAL_ERROR "the example delivered no treasure:\n${step_output}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
