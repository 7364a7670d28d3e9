# One reproducible fuzz run (ctest `<target>_run`): a fixed number of inputs from a fixed seed,
# starting from the seed corpus alone in a fresh working corpus, so the verdict depends on the
# commit only, not on the machine's speed or on earlier runs in the same build tree.
#   cmake -DFUZZER=bin -DWORK=dir -DSEEDS=dir -DRUNS=N -DSEED=S [-DDICT=file] -P run_fixed.cmake
foreach(v FUZZER WORK SEEDS RUNS SEED)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_fixed.cmake: -D${v}= missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK}/corpus)
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
set(dict)
if(DICT)
  set(dict -dict=${DICT})
endif()
# -timeout is a hang detector only (10 s for one input); it does not bound the run.
# Address-space randomisation off (setarch -R): libFuzzer's mutations take values from the
# comparisons it traces, pointer comparisons included, so with ASLR the same seed explores
# other inputs from the first few hundred on.
find_program(SETARCH setarch)
set(norandom)
if(SETARCH)
  set(norandom ${SETARCH} -R)
endif()
execute_process(
  COMMAND ${norandom} ${FUZZER} -seed=${SEED} -runs=${RUNS} -timeout=10 -rss_limit_mb=2048 -reload=0 ${dict}
          -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/ ${WORK}/corpus ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER}: exit ${rc}; the reproducer is in ${WORK}/artifacts/ "
                      "(replay: ${FUZZER} <file>)")
endif()
