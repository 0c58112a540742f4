#!/usr/bin/env bash
# Installs the build tree BUILD into a temporary prefix, checks that the installed povcodec
# writes an image, then configures, builds and runs the consumer project against the library.
# Usage: run.sh BUILD_DIR
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
[[ -f "$tmp/prefix/lib/cmake/povcodec/povcodecConfig.cmake" ]] || { echo "no package config installed"; exit 1; }
# The installed executable finds its image module (prefix/lib/povcodec, src/image/image_codecs.h).
"$tmp/prefix/bin/povcodec" scheme fs264 --exr "$tmp/fs.exr" --exr-height 16 >/dev/null ||
  { echo "the installed povcodec cannot write an image"; exit 1; }
[[ $(od -An -tx1 -N4 "$tmp/fs.exr" | tr -d ' ') == 762f3101 ]] || { echo "the installed povcodec wrote no EXR"; exit 1; }
# Build the consumer the way the library was built (compiler and flags: the asan preset's
# library needs the sanitizer runtime at link time).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
cmake -S "$here" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$(cache CMAKE_CXX_COMPILER)" -DCMAKE_CXX_FLAGS="$(cache CMAKE_CXX_FLAGS)" \
  -DCMAKE_EXE_LINKER_FLAGS="$(cache CMAKE_EXE_LINKER_FLAGS)" >/dev/null
cmake --build "$tmp/build" -j "$(nproc)" >/dev/null
"$tmp/build/consumer"
