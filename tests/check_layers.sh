#!/usr/bin/env bash
# docs/architecture.md's include rules: each layer includes only itself and the layers below it,
# and the real-time core nothing but the standard library.
set -euo pipefail
cd "$1"
allowed() {  # layer -> the posicast folders its files may include
  case $1 in
    rt) echo "rt" ;;
    analysis) echo "rt analysis" ;;
    io) echo "rt analysis io" ;;
    sim) echo "rt analysis sim" ;;
  esac
}
bad=0
for layer in rt analysis io sim; do
  ok=$(allowed $layer)
  for f in include/posicast/$layer/*.hpp src/$layer/*.cpp; do
    while IFS= read -r inc; do
      dir=${inc#posicast/}; dir=${dir%%/*}
      if ! grep -qw -- "$dir" <<<"$ok"; then echo "$f includes $inc (layer $layer may include: $ok)"; bad=1; fi
    done < <(sed -n 's/^#include *"\(posicast\/[^"]*\)".*/\1/p' "$f")
    if [ $layer = rt ] && grep -nE '^#include *<(fmt|Eigen|CLI|nlohmann|fast_float)' "$f"; then
      echo "$f: the real-time core includes a library"; bad=1
    fi
  done
done
if grep -rlE '#include *"(commands|options)' include src; then echo "the library includes cli/"; bad=1; fi
[ $bad -eq 0 ] && echo "layers: ok"
exit $bad
