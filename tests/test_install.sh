#!/usr/bin/env bash
# Installs the built library into a scratch prefix, builds example 01 against the installed
# package (find_package(posicast)), and runs it.
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/install" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DEXAMPLE="$src/examples/01_predict_deadzone.cpp" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
