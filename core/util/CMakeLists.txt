# fuzzynav::util — small header-only helpers shared by the tools (no middleware, no I/O).
add_library(fuzzynav_util INTERFACE)
add_library(fuzzynav::util ALIAS fuzzynav_util)
target_include_directories(fuzzynav_util INTERFACE ${FUZZYNAV_INCLUDE_ROOT})
