#!/usr/bin/env bash
# The main-job command of README.md: installs what is missing, builds, and runs the demo.
# It runs what exists today and says so (see README "Quick start").
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
bin=build/release/bin
mkdir -p out
if [[ -x $bin/fuzzynavd && -x $bin/fuzzynav-sim ]]; then
  exec bash deploy/closed-loop-demo.sh "$@"
elif [[ -x $bin/fuzzynav-sim ]]; then
  echo "demo: the daemon is not built yet; running the simulator in-process"
  $bin/fuzzynav-sim run --world config/worlds/u_trap.txt --planner fuzzy --svg out/demo.svg "$@"
  echo "demo: picture written to out/demo.svg"
elif [[ -x $bin/fuzzynav-fis ]]; then
  echo "demo: only the fuzzy engine exists yet; evaluating a shipped rule base"
  $bin/fuzzynav-fis check config/rules/obstacle_danger.fll
else
  echo "demo: only the build skeleton exists yet: built and tested; nothing to run"
  ctest --preset release
fi
