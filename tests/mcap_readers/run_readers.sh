#!/usr/bin/env bash
# ctest mcap_readers (label readers; deploy/test.sh's release stage runs it): the independent
# MCAP readers of check.mjs over files that fuzzynav-mcap-sample writes.
# Usage: run_readers.sh SOURCE_DIR WORK_DIR SAMPLE_TOOL [RECORDING [DAEMON_DIR]]
# RECORDING: a file of fuzzynav-sim run --record, read by check_recording.mjs too (issue 20);
# DAEMON_DIR: the folder of tests/record/daemon_record_e2e.sh, whose fastdds/*.mcap (a daemon
# stopped cleanly) and killed/*.mcap (a SIGKILLed daemon) check_recording.mjs reads as well.
# The packages pinned by package-lock.json are installed into WORK_DIR (tests/tools/pinned_node.sh).
set -euo pipefail
src=$1 work=$2 sample=$3 recording=${4:-} daemon_dir=${5:-}

here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=../tools/pinned_node.sh
source "$here/../tools/pinned_node.sh"
require_node mcap_readers
install_pinned mcap_readers "$src" "$work"
cd "$work"
if [[ -z $recording ]]; then
  exec node check.mjs --sample "$sample" --workdir "$work/files"
fi
node check.mjs --sample "$sample" --workdir "$work/files"
args=(--file "$recording")
if [[ -n $daemon_dir ]]; then
  shopt -s nullglob
  complete=("$daemon_dir"/fastdds/*.mcap)
  killed=("$daemon_dir"/killed/*.mcap)
  if ((${#complete[@]} == 0 || ${#killed[@]} == 0)); then
    echo "mcap_readers: no daemon recordings in $daemon_dir/fastdds and $daemon_dir/killed" >&2
    exit 1
  fi
  for f in "${complete[@]}"; do args+=(--file "$f"); done
  for f in "${killed[@]}"; do args+=(--killed "$f"); done
fi
exec node check_recording.mjs "${args[@]}"
