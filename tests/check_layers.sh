#!/usr/bin/env bash
# docs/architecture.md's include rules: each layer includes only itself and the layers below it,
# and the real-time core nothing but the C++ standard library and itself (its public headers and
# the private ones in src/rt/); the C interface (c) includes rt, its C header only C headers.
set -euo pipefail
cd "$1"
allowed() {  # layer -> the posicast folders its files may include
  case $1 in
    rt) echo "rt" ;;
    c) echo "rt c" ;;
    analysis) echo "rt analysis" ;;
    io) echo "rt analysis io" ;;
    identify) echo "rt analysis identify" ;;
    sim) echo "rt analysis identify sim" ;;
  esac
}
bad=0
for layer in rt c analysis io identify sim; do
  ok=$(allowed "$layer")
  for f in include/posicast/$layer/*.hpp include/posicast/$layer/detail/*.hpp include/posicast/$layer/*.h src/$layer/*.hpp src/$layer/*.cpp; do
    [ -e "$f" ] || continue  # a layer without private headers
    # Every include, quoted or bracketed: "posicast/<dir>/..." must be an allowed layer.
    while IFS= read -r inc; do
      if [[ $f == *.h && ( $inc == */* || $inc != *.h ) ]]; then
        echo "$f includes $inc: a C header includes only C standard headers"; bad=1
      fi
      case $inc in
        posicast/*)
          dir=${inc#posicast/}; dir=${dir%%/*}
          grep -qw -- "$dir" <<<"$ok" || { echo "$f includes $inc (layer $layer may include: $ok)"; bad=1; } ;;
        *)
          # In rt anything else must be a standard header (no directory, no extension) or one of
          # the layer's own private headers (src/rt/NAME.hpp).
          if [ "$layer" = rt ] && [[ $inc == */* || ($inc == *.* && ! -e src/rt/$inc) ]]; then
            echo "$f includes $inc: the real-time core includes only the standard library"; bad=1
          fi ;;
      esac
    done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]\([^>"]*\)[>"].*/\1/p' "$f")
  done
done
if grep -rlE '#[[:space:]]*include[[:space:]]*[<"](commands|options)' include src; then echo "the library includes cli/"; bad=1; fi
[ $bad -eq 0 ] && echo "layers: ok"
exit $bad
