#!/usr/bin/env bash
# Installs the Debian 12 packages that fuzzynav's build, tests and tools need.
# Idempotent and non-interactive: when everything is present it only runs dpkg-query.
# Usage: deploy/install-deps.sh [--dev]   (--dev adds the sanitizer/fuzzing/CI extras; default: all)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  clang clang-format clang-tidy libclang-rt-14-dev
  # the aarch64 compile check of the engine (ctest fuzzy_aarch64_build)
  g++-aarch64-linux-gnu
  # middleware
  libfastrtps-dev libfastcdr-dev fastddsgen
  # the Fast DDS Discovery Server (`fastdds discovery`, dds.fastdds_discovery_servers) and its
  # test, tests/discovery_server
  fastdds-tools
  cyclonedds-dev cyclonedds-tools
  # core libraries
  libeigen3-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev libsystemd-dev
  libfuzzylite-dev fuzzylite
  # recording (server/record, issue 20): MCAP chunks compressed with zstd, CRC-32 from zlib
  libzstd-dev zlib1g-dev
  # fuzzynav-viz (server/viz, issue 21): the Foxglove WebSocket server (header-only)
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev
  # its page test (tests/viz_live): headless Chromium driven by puppeteer-core, a font to draw with
  chromium fonts-dejavu-core
  # tests and benchmarks (tshark: the RTPS wire conformance test; DEBIAN_FRONTEND=noninteractive
  # below answers wireshark-common/install-setuid with its default, no; rt-tests: cyclictest,
  # the wake-up lateness reference of fuzzynav-bench loop; jq: the episode JSON and status of the
  # hot standby failover test, tests/failover)
  libgtest-dev libgmock-dev googletest libbenchmark-dev tshark rt-tests jq
  # ip netns, veth pairs and a bridge: the test hosts of tests/failover/netns_hosts.sh; ss
  iproute2
  # the system test (tests/deploy/system_test.sh): boots systemd in a container
  systemd-container
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null || true)
  [[ "$status" == ii* ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
# Stale or empty lists: refresh once, then install; retry once with a fresh update on failure.
$SUDO apt-get update -qq
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
