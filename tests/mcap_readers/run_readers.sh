#!/usr/bin/env bash
# ctest mcap_readers (label readers; deploy/test.sh's release stage runs it): the independent
# MCAP readers of check.mjs over files that fuzzynav-mcap-sample writes.
# Usage: run_readers.sh SOURCE_DIR WORK_DIR SAMPLE_TOOL [RECORDING [DAEMON_DIR]]
# RECORDING: a file of fuzzynav-sim run --record, read by check_recording.mjs too (issue 20);
# DAEMON_DIR: the folder of tests/record/daemon_record_e2e.sh, whose fastdds/*.mcap (a daemon
# stopped cleanly) and killed/*.mcap (a SIGKILLed daemon) check_recording.mjs reads as well.
# The packages pinned by package-lock.json are installed into WORK_DIR (in the build folder,
# never the source tree): `npm ci --offline` from npm's cache when it has them, else `npm ci`
# from the registry; nothing is reinstalled while the lock file is unchanged.
set -euo pipefail
src=$1 work=$2 sample=$3 recording=${4:-} daemon_dir=${5:-}

for tool in node npm; do
  command -v "$tool" >/dev/null || { echo "mcap_readers: $tool not found (Node.js >= 20 needed)" >&2; exit 1; }
done
major=$(node -p 'process.versions.node.split(".")[0]')
if ((major < 20)); then
  echo "mcap_readers: Node.js $(node --version) found, >= 20 needed" >&2
  exit 1
fi

mkdir -p "$work"
cp "$src/package.json" "$src/package-lock.json" "$src/check.mjs" "$src/check_recording.mjs" \
  "$src/common.mjs" "$work/"
cd "$work"
stamp=node_modules/.fuzzynav-package-lock.json
if ! cmp -s package-lock.json "$stamp" 2>/dev/null; then
  if ! npm ci --offline --no-audit --no-fund >npm-ci.log 2>&1; then
    echo "mcap_readers: npm's cache lacks a package, installing from the registry"
    npm ci --no-audit --no-fund
  fi
  cp package-lock.json "$stamp"
fi
echo "mcap_readers: $(node --version), $(npm ls --depth=0 2>/dev/null | tail -n +2 | tr -s ' \n' ' ')"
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
