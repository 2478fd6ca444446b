# Runs `utexgen validate` on a pipeline with five mistakes and checks every one is reported.
execute_process(COMMAND ${UTEXGEN} validate --plugin-dir ${PLUGIN_DIR} ${PIPELINE}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(text "${out}${err}")
if(NOT status EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got '${status}'; output:\n${text}")
endif()
foreach(expected
    "/nodes/read/params/scael: error: unknown parameter 'scael'"
    "/nodes/read/params/offset: error: parameter 'offset' (int): must be <= 1000"
    "/nodes/total/type: error: unknown node type 'Ad'"
    "/nodes/text/inputs/value: error: connection to unknown node 'sum'"
    "/nodes/base/inputs: error: required input 'config' (Scene) is not connected"
    "5 problems")
  string(FIND "${text}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "missing '${expected}' in output:\n${text}")
  endif()
endforeach()
