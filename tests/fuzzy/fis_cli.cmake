# ctest driver for fuzzynav-fis (cmake -P): MODE = eval | check | surface.
#   eval:    output byte-identical to `fuzzylite -i FILE -of fld -d IN -dheader true
#            -dinputs true -decimals N`
#   check:   a broken rule base exits 65 with "FILE:LINE: message" on stderr
#   surface: writes a labelled SVG
if(MODE STREQUAL "eval")
  execute_process(COMMAND ${FUZZYLITE} -i ${FILE} -of fld -d ${INPUTS} -dheader true -dinputs true
                          -decimals ${DECIMALS}
                  OUTPUT_FILE ${WORK}/expected.fld RESULT_VARIABLE rc_ref)
  execute_process(COMMAND ${FIS} eval ${FILE} --inputs ${INPUTS} --decimals ${DECIMALS}
                  OUTPUT_FILE ${WORK}/actual.fld RESULT_VARIABLE rc)
  if(NOT rc_ref EQUAL 0 OR NOT rc EQUAL 0)
    message(FATAL_ERROR "exit codes: fuzzylite ${rc_ref}, fuzzynav-fis ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/expected.fld ${WORK}/actual.fld
                  RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "fuzzynav-fis eval differs from fuzzylite: diff ${WORK}/expected.fld ${WORK}/actual.fld")
  endif()
elseif(MODE STREQUAL "check")
  file(WRITE ${WORK}/broken.fll "Engine: broken\nInputVariable: x\n  range: 0 1\n  term: lo Ramp 1 0\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: a Triangle 0 0.5 1\nRuleBlock: r\n  implication: Minimum\n  rule: if x is high then y is a\n")
  execute_process(COMMAND ${FIS} check ${WORK}/broken.fll RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 65 OR NOT err MATCHES "^${WORK}/broken.fll:12: ")
    message(FATAL_ERROR "expected exit 65 and '${WORK}/broken.fll:12: ...', got ${rc}: ${err}")
  endif()
  execute_process(COMMAND ${FIS} check ${FILE} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "inputs")
    message(FATAL_ERROR "check of a valid file failed: ${rc} ${out}")
  endif()
elseif(MODE STREQUAL "surface")
  execute_process(COMMAND ${FIS} surface ${FILE} -o ${WORK}/surface.svg --resolution 20
                  RESULT_VARIABLE rc)
  file(READ ${WORK}/surface.svg svg)
  if(NOT rc EQUAL 0 OR NOT svg MATCHES "<svg" OR NOT svg MATCHES ">service<" OR NOT svg MATCHES ">food<")
    message(FATAL_ERROR "surface SVG missing or unlabelled (exit ${rc})")
  endif()
endif()
