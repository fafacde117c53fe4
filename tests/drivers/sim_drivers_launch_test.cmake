# The container runs the simulator drivers of sim_drivers.launch.yaml, and exits non-zero with
# the world parser's file:line: key message when the world file is malformed.
execute_process(COMMAND ${CONTAINER} ${LAUNCH} --check RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sim_drivers.launch.yaml does not check (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${CONTAINER} ${LAUNCH} --duration 1 RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 0 OR NOT "${out}${err}" MATCHES "simulating 'office_room'")
  message(FATAL_ERROR "sim_drivers.launch.yaml did not run (${rc}): ${out} ${err}")
endif()

file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/bad_world.yaml
     "walls:\n  - {from: [0, 0], to: [4, 0]}\nnodes:\n  - {id: 1, position: [1, 1]}\n"
     "  - {id: 2, position: [2, 1]}\nedges: [[1, 3]]\nstart: {node: 1}\n")
file(WRITE ${WORK}/bad.launch.yaml
     "components:\n  - name: sim\n    class: lookout::sim::Simulator\n"
     "    parameters: {world: \"$(dirname)/bad_world.yaml\"}\n")
execute_process(COMMAND ${CONTAINER} ${WORK}/bad.launch.yaml --duration 1 RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(rc EQUAL 0 OR NOT err MATCHES "bad_world.yaml:6: edges")
  message(FATAL_ERROR "a malformed world was not reported as file:line: key (${rc}): ${err}")
endif()
