# fuzzynav-sim as a process (issue 22): `worlds dynamic` rewrites the shipped worlds of
# config/worlds/dynamic byte for byte from the command in their headers, its help states the
# speeds, counts and curves, --over-barn layers movers over BARN files, and a bad mover line
# exits 65 with FILE:LINE.
#   cmake -DSIM=fuzzynav-sim -DSRC=source-dir -DBARN=barn-dir -DWORK=dir -P worlds_cli.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(run_sim out_var rc_var)
  execute_process(COMMAND ${SIM} ${ARGN} WORKING_DIRECTORY ${WORK}
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  set(${out_var} "${out}${err}" PARENT_SCOPE)
  set(${rc_var} ${rc} PARENT_SCOPE)
endfunction()

foreach(d easy medium hard)
  run_sim(out rc worlds dynamic --difficulty ${d} --count 20 --seed 1 --out config/worlds/dynamic)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "worlds dynamic --difficulty ${d}: exit ${rc}: ${out}")
  endif()
endforeach()
file(GLOB shipped RELATIVE ${SRC}/config/worlds/dynamic ${SRC}/config/worlds/dynamic/*.txt)
list(LENGTH shipped n)
if(NOT n EQUAL 60)
  message(FATAL_ERROR "expected 60 shipped worlds, found ${n}")
endif()
foreach(f ${shipped})
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${SRC}/config/worlds/dynamic/${f}
                          ${WORK}/config/worlds/dynamic/${f} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "${f}: the command in its header does not rewrite it byte for byte")
  endif()
endforeach()

run_sim(help rc worlds dynamic --help)
foreach(needle "2 to 5 moving cylinders of radius 0.5 m" "Catmull-Rom" "easy 0.2-0.5"
               "medium 0.5-1.0" "hard 1.0-1.5 m/s" "timeout 100 s" "--over-barn")
  string(FIND "${help}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "worlds dynamic --help does not say '${needle}':\n${help}")
  endif()
endforeach()

run_sim(out rc worlds dynamic --difficulty hard --count 2 --seed 9 --over-barn ${BARN} --out ob)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--over-barn: exit ${rc}: ${out}")
endif()
file(READ ${WORK}/ob/hard_world_001.txt layered)
file(READ ${BARN}/world_001.txt base)
string(FIND "${layered}" "${base}" at)
string(FIND "${layered}" "\nmover m2 disc 0.500 curve speed " mover_at)
if(at EQUAL -1 OR mover_at EQUAL -1 OR NOT EXISTS ${WORK}/ob/hard_world_002.txt)
  message(FATAL_ERROR "--over-barn did not keep the BARN file and add movers:\n${layered}")
endif()

file(WRITE ${WORK}/bad.txt "start 0 0 0\ngoal 5 0\nmover a disc 0.5 zigzag speed 1 points 0 0 1 1\n")
run_sim(out rc run --world bad.txt)
string(FIND "${out}" "bad.txt:3: mover a: unknown mode 'zigzag'" at)
if(NOT rc EQUAL 65 OR at EQUAL -1)
  message(FATAL_ERROR "bad mover line: expected exit 65 and FILE:LINE, got ${rc}: ${out}")
endif()
