#!/usr/bin/env bash
# The main-job command of README.md: installs what is missing, builds (release preset), then
# starts fuzzynavd and closes the loop with fuzzynav-sim over DDS on a default demo world,
# printing the outcome and writing out/demo.svg, with the live view fuzzynav-viz serving on
# 127.0.0.1:8765 meanwhile (deploy/closed-loop-demo.sh does the run and prints its address).
#   bash deploy/demo.sh [extra fuzzynav-sim run options]
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target fuzzynavd fuzzynav-sim fuzzynav-ctl fuzzynav-viz
exec bash deploy/closed-loop-demo.sh "$@"
