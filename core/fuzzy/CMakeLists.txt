# The fuzzy engine: fuzzylite import, compile to a flat evaluator, the fuzzynav-fis tool.
add_library(fuzzynav_fuzzy STATIC
  compiled_engine.cpp
  compiler.cpp
  hedge.cpp
  importer.cpp
  norm.cpp
  term.cpp)
add_library(fuzzynav::fuzzy ALIAS fuzzynav_fuzzy)
target_include_directories(fuzzynav_fuzzy PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_fuzzy PUBLIC PkgConfig::FUZZYLITE PRIVATE fuzzynav::options)

add_subdirectory(cli)
