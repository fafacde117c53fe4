# lookout-render writes a PNG for a node, and rejects a bad zoom with an error exit.
file(REMOVE ${OUT})
execute_process(COMMAND ${RENDER} --world ${WORLD} --node 1 --pan 10 --tilt -5 --zoom 2
                        --out ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT})
  message(FATAL_ERROR "lookout-render failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${RENDER} --world ${WORLD} --node 1 --zoom 20 --out ${OUT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "range")
  message(FATAL_ERROR "lookout-render accepted zoom 20: ${rc} ${err}")
endif()
execute_process(COMMAND ${RENDER} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "DEGREES")
  message(FATAL_ERROR "lookout-render --help does not say angles are degrees")
endif()
