# The fuzzy engine: fuzzylite import, compile to a flat evaluator, the fuzzynav-fis tool.
add_library(fuzzynav_fuzzy STATIC
  compiled_engine.cpp
  compiler.cpp
  fast_path.cpp
  hedge.cpp
  importer.cpp
  integral_defuzzifiers.cpp
  load_error.cpp
  norm.cpp
  rule_evaluation.cpp
  simd_kernels.cpp
  term.cpp)
add_library(fuzzynav::fuzzy ALIAS fuzzynav_fuzzy)
target_include_directories(fuzzynav_fuzzy PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
# No floating-point contraction (a*b+c as one FMA instruction), so that every instruction set
# and architecture computes the same values (aarch64 has FMA in its base instruction set).
target_compile_options(fuzzynav_fuzzy PRIVATE -ffp-contract=off)
target_link_libraries(fuzzynav_fuzzy PUBLIC PkgConfig::FUZZYLITE PRIVATE fuzzynav::options)

add_subdirectory(cli)
