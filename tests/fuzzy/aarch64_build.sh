#!/usr/bin/env bash
# ctest fuzzy_aarch64_build: compiles the engine library (core/fuzzy) for aarch64 with the
# project's warnings as errors and checks that every object is aarch64 code and that the
# kernels are the portable ones (core/fuzzy/simd_kernels.cpp: scalar, no SSE2 or AVX2).
# Nothing is linked or run (no aarch64 fuzzylite here): a compile check.
#
# Usage: aarch64_build.sh WORK_DIR FUZZYLITE_HEADERS INCLUDE_ROOT FLAG... -- SOURCE...
#   FUZZYLITE_HEADERS: the host's fl/ header folder (plain C++, the same on every architecture)
# Exits 77 (ctest: skipped) when aarch64-linux-gnu-g++ (or $FUZZYNAV_AARCH64_CXX) is absent.
set -euo pipefail

cxx=${FUZZYNAV_AARCH64_CXX:-aarch64-linux-gnu-g++}
if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "SKIP: $cxx not found: install g++-aarch64-linux-gnu (deploy/install-deps.sh)"
  exit 77
fi
nm=${cxx%g++}nm
readelf=${cxx%g++}readelf

work=$1 fl_headers=$2 include_root=$3
shift 3
flags=()
while (($# > 0)) && [[ $1 != -- ]]; do
  flags+=("$1")
  shift
done
shift  # --
(($# > 0)) || { echo "FAIL: no sources given"; exit 1; }

macros=$("$cxx" -dM -E -x c++ /dev/null)
if ! grep -q '^#define __aarch64__ 1$' <<<"$macros"; then
  echo "FAIL: $cxx does not define __aarch64__"
  exit 1
fi

# Only fl/ from the host's /usr/include: the rest of it is the host's C library.
rm -rf "$work"
mkdir -p "$work/include"
ln -s "$fl_headers" "$work/include/fl"

status=0
for source in "$@"; do
  object=$work/$(basename "$source" .cpp).o
  if ! "$cxx" "${flags[@]}" -I"$include_root" -isystem "$work/include" -c "$source" -o "$object"; then
    echo "FAIL: $source does not compile for aarch64"
    status=1
    continue
  fi
  machine=$("$readelf" -h "$object" | sed -n 's/^ *Machine: *//p')
  if [[ $machine != AArch64 ]]; then
    echo "FAIL: $object is '$machine' code, not AArch64"
    status=1
  fi
  if [[ $(basename "$source") == simd_kernels.cpp ]]; then
    symbols=$("$nm" -C "$object")
    if ! grep -q '::scalar::fused_centroid(' <<<"$symbols"; then
      echo "FAIL: simd_kernels.o has no scalar kernels"
      status=1
    fi
    if grep -qE '::(sse2|avx2)::' <<<"$symbols"; then
      echo "FAIL: simd_kernels.o has x86 kernels on aarch64"
      status=1
    fi
  fi
done
((status == 0)) && echo "aarch64: $# sources compiled ($cxx, ${flags[*]})"
exit $status
