#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds against the installed package, as users do:
#  1. example 01 with find_package(posicast 0.2) and the umbrella target;
#  2. example 02 with posicast::rt alone, -fno-exceptions -fno-rtti, fmt and Eigen unfindable,
#     and a check that its translation unit includes no fmt or Eigen header;
#  3. examples 02 and 01 through pkg-config (posicast-rt.pc, posicast.pc), and the installed CLI.
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null

cmake -S "$src/tests/install" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      -DEXAMPLE="$src/examples/01_predict_deadzone.cpp" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"

cmake -S "$src/tests/install" -B "$work/firmware" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DFIRMWARE=ON \
      -DEXAMPLE="$src/examples/02_firmware_loop.cpp" >/dev/null
cmake --build "$work/firmware" >/dev/null
"$work/firmware/consumer"

cxx=${CXX:-c++}
inc=$("$cxx" -std=c++20 -fno-exceptions -fno-rtti -I"$prefix/include" -M "$src/examples/02_firmware_loop.cpp")
if grep -qE '/(fmt|eigen3|Eigen)/' <<<"$inc"; then
  echo "example 02 includes fmt or Eigen headers:"; grep -E '/(fmt|eigen3|Eigen)/' <<<"$inc"; exit 1
fi

libdir=$(dirname "$(find "$prefix" -name posicast-rt.pc | head -n 1)")
flags=$(PKG_CONFIG_PATH=$libdir pkg-config --cflags --libs posicast-rt)
# shellcheck disable=SC2086
"$cxx" -fno-exceptions -fno-rtti "$src/examples/02_firmware_loop.cpp" $flags -o "$work/firmware-pc"
"$work/firmware-pc" | grep -q "residual sway 0.0485"
# shellcheck disable=SC2046
"$cxx" "$src/examples/01_predict_deadzone.cpp" $(PKG_CONFIG_PATH=$libdir pkg-config --cflags --libs posicast) \
       -o "$work/consumer-pc"
"$work/consumer-pc" | grep -q "eq. 26 says 0.0485"

"$prefix/bin/posicast" shaper --freq 0.25 | grep -q "zv shaper"
echo "installed package: ok"
