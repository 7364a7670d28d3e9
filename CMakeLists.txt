cmake_minimum_required(VERSION 3.25)
project(fuzzynav VERSION 0.1.0 DESCRIPTION "Fuzzy local path planning and obstacle avoidance service"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable (tools, daemon, tests, benchmarks) lands in <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Installed like a Debian package (binaries in /usr/bin, config in /etc/fuzzynav), so the
# units configured at build time match both `cmake --install` and the .deb.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()

option(FUZZYNAV_WERROR "Treat warnings in fuzzynav's own code as errors" ON)
option(FUZZYNAV_WITH_FASTDDS "Build the Fast DDS transport backend" ON)
option(FUZZYNAV_WITH_CYCLONEDDS "Build the Cyclone DDS transport backend" ON)
option(FUZZYNAV_WITH_MIDDLEWARE "Build the daemon and DDS links (OFF: core, simulator and their tests only)" ON)
option(FUZZYNAV_BUILD_TESTS "Build unit/integration tests and benchmarks" ON)
set(FUZZYNAV_SANITIZE "" CACHE STRING "Sanitizers for fuzzynav's own code: '', 'address,undefined' or 'thread'")

# --- dependencies (all Debian 12 packages; see deploy/install-deps.sh) ---------------------
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# --- warnings and sanitizers, applied to our targets only (never to generated code) ------
add_library(fuzzynav_options INTERFACE)
add_library(fuzzynav::options ALIAS fuzzynav_options)
target_compile_options(fuzzynav_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${FUZZYNAV_WERROR}>:-Werror>)
if(FUZZYNAV_SANITIZE)
  set(_san -fsanitize=${FUZZYNAV_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # Sanitizers must cover every object in the process, generated code included.
  add_compile_options(${_san})
  add_link_options(${_san})
endif()

# The BARN worlds: ../shared/data/barn beside the repository (as in CI), else the workplace copy.
get_filename_component(_barn "${PROJECT_SOURCE_DIR}/../shared/data/barn" ABSOLUTE)
if(NOT EXISTS ${_barn}/world_001.txt)
  set(_barn /work/shared/data/barn)
endif()
set(FUZZYNAV_BARN_DIR ${_barn} CACHE PATH "Folder of the BARN world files (tests and benchmarks)")

# The include root is the repository: #include "core/fuzzy/engine.hpp" names the folder.
set(FUZZYNAV_INCLUDE_ROOT ${PROJECT_SOURCE_DIR})

add_subdirectory(core)
# The MCAP recording layer (issue 20) has no middleware: the daemon and the simulator link it.
add_subdirectory(server/record)
add_subdirectory(sim_client)
if(FUZZYNAV_WITH_MIDDLEWARE)
  add_subdirectory(idl)
  add_subdirectory(server)
endif()
if(FUZZYNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Last: install rules and packaging refer to the targets defined above.
add_subdirectory(deploy)

# One command for both linters: cmake --build --preset release --target lint
add_custom_target(lint
  COMMAND ${PROJECT_SOURCE_DIR}/.ci/lint ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "clang-format and clang-tidy over the tree")
