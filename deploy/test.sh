#!/usr/bin/env bash
# The test command of README.md (and of CI): installs what is missing, builds, runs every test
# on the release build, then the unit tests again under AddressSanitizer + UBSan, then the
# libFuzzer targets (clang, ASan + UBSan): each fuzzes for 60 s and replays its seed corpus and
# regression inputs (tests/fuzz; ctest label fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
jobs=$(nproc)
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"
cmake --preset asan
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"
cmake --preset fuzz
cmake --build --preset fuzz -j "$jobs"
ctest --preset fuzz -j "$jobs"
