#!/usr/bin/env bash
# Installs the build into a scratch prefix and builds against the installed package, as users do:
#  1. example 01 with find_package(posicast 0.2) and the umbrella target;
#  2. example 02 with posicast::rt alone, -fno-exceptions -fno-rtti, fmt and Eigen unfindable,
#     and a check that its translation unit includes no fmt or Eigen header;
#  3. examples 02, 03 and 01 through pkg-config (posicast-rt.pc, posicast.pc), and the installed CLI;
#  4. the embedded build (POSICAST_RT_ONLY: posicast::rt itself without exceptions or RTTI),
#     installed, example 02 against it, and a library that needs no C++ exception runtime;
#  5. the C example 01 built with cc through posicast-c.pc against both installs, and with
#     find_package(posicast COMPONENTS c) linked by the C compiler: the same output each time;
#  6. the installed Python package imports (when the build has it).
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null

cmake -S "$src/tests/install" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      -DEXAMPLE="$src/examples/01_predict_deadzone.cpp" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer" | grep "eq. 26 says 0.0485"

cmake -S "$src/tests/install" -B "$work/firmware" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DFIRMWARE=ON \
      -DEXAMPLE="$src/examples/02_firmware_loop.cpp" >/dev/null
cmake --build "$work/firmware" >/dev/null
"$work/firmware/consumer" | grep "residual sway 0.0485"

cxx=${CXX:-c++}
# Example 02's headers: posicast's own and the standard library's (C++ and C), nothing else.
deps=$("$cxx" -std=c++20 -fno-exceptions -fno-rtti -I"$prefix/include" -M "$src/examples/02_firmware_loop.cpp" |
       tr -s ' \\' '\n\n' | grep '^/')
others=$(grep -vE "^$prefix/include/posicast/|^$src/examples/|^/usr/include/c\+\+/|^/usr/include/[^/]+-linux-gnu/|^/usr/include/(linux|asm|asm-generic)/|^/usr/include/[^/]+\$|^/usr/lib/gcc/" <<<"$deps" || true)
if [ -n "$others" ]; then
  echo "example 02 includes headers beyond posicast's and the standard library's:"; echo "$others"; exit 1
fi

libdir=$(dirname "$(find "$prefix" -name posicast-rt.pc | head -n 1)")
flags=$(PKG_CONFIG_PATH=$libdir pkg-config --cflags --libs posicast-rt)
# shellcheck disable=SC2086
"$cxx" -fno-exceptions -fno-rtti "$src/examples/02_firmware_loop.cpp" $flags -o "$work/firmware-pc"
"$work/firmware-pc" | grep -q "residual sway 0.0485"
# shellcheck disable=SC2086
"$cxx" -std=c++20 -fno-exceptions -fno-rtti "$src/examples/03_fixed_structure_loop.cpp" $flags -o "$work/fixed-pc"
"$work/fixed-pc" | grep -q "same bits as ShaperStream -> ChainStream: yes"
# shellcheck disable=SC2046
"$cxx" "$src/examples/01_predict_deadzone.cpp" $(PKG_CONFIG_PATH=$libdir pkg-config --cflags --libs posicast) \
       -o "$work/consumer-pc"
"$work/consumer-pc" | grep -q "eq. 26 says 0.0485"

"$prefix/bin/posicast" shaper --freq 0.25 | grep -q "zv shaper"

cmake -S "$src" -B "$work/rt-only" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPOSICAST_RT_ONLY=ON >/dev/null
cmake --build "$work/rt-only" >/dev/null
cmake --install "$work/rt-only" --prefix "$work/rt-prefix" >/dev/null
cmake -S "$src/tests/install" -B "$work/firmware-rt-only" -G Ninja -DCMAKE_PREFIX_PATH="$work/rt-prefix" \
      -DFIRMWARE=ON -DEXAMPLE="$src/examples/02_firmware_loop.cpp" >/dev/null
cmake --build "$work/firmware-rt-only" >/dev/null
"$work/firmware-rt-only/consumer" | grep -q "residual sway 0.0485"
for name in rt c; do
  lib=$(find "$work/rt-prefix" -name "libposicast-$name.a")
  [ -n "$lib" ] || { echo "the embedded install has no libposicast-$name.a"; exit 1; }
  if nm "$lib" | grep -E ' U (__gxx_personality_v0|_Unwind_Resume|__cxa_throw)$'; then
    echo "the embedded posicast::$name still needs the C++ exception runtime"; exit 1
  fi
done

# The C interface from C: cc, C99, only what posicast-c.pc says (the C++ runtime libraries included).
cc=${CC:-cc}
for p in "$prefix" "$work/rt-prefix"; do
  pcdir=$(dirname "$(find "$p" -name posicast-c.pc | head -n 1)")
  # shellcheck disable=SC2046
  "$cc" -std=c99 -Wall -Wextra -pedantic -Werror "$src/examples/c/01_shaper_stream.c" \
        $(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs posicast-c) -o "$p/c-example"
  "$p/c-example" >"$p/c-example.out"
  grep -q "^checksum: " "$p/c-example.out"
done
cmp "$prefix/c-example.out" "$work/rt-prefix/c-example.out"
cmake -S "$src/tests/install" -B "$work/c-consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DC_EXAMPLE=ON \
      -DEXAMPLE="$src/examples/c/01_shaper_stream.c" >/dev/null
cmake --build "$work/c-consumer" >/dev/null
"$work/c-consumer/consumer" | cmp - "$prefix/c-example.out"

# The Python package, where the build installed one (python/ builds it; skipped otherwise).
core=$(find "$prefix" -name '_core*.so' | head -n 1)
if [ -n "$core" ]; then
  PYTHONPATH=$(dirname "$(dirname "$core")") /usr/bin/python3 -c \
    "import posicast; print(posicast.shaper('zv', freq=0.25).duration)" | grep -q '^2'
fi
echo "installed package: ok"
