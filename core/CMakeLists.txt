# core/: algorithms with no middleware, no clock and no I/O beyond loading.
#   fuzzy/     the fuzzy engine: fuzzylite import, compile to a flat evaluator
#   geometry/  frames, angles, rays on Eigen
#   planner/   the planner interface, the paper's fuzzy planner, APF, VFH+, trap escape
#   params/    parameter schema (unit, bounds, default, doc) and YAML loading
#   util/      small header-only helpers shared by the tools (XML escaping)
foreach(part fuzzy geometry params planner util)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
