#!/usr/bin/env bash
# The explorer (docs/explorer.md). `make explorer`, `make explorer-test` and `make explorer-bench`
# call it after installing the Debian packages each needs (emscripten, esbuild; chromium).
#   scripts/explorer.sh build BUILD_WASM PAGE            posicast.js with emcc, the npm packages, the page
#   scripts/explorer.sh test  BUILD_WASM PAGE POSICAST SHOTS   the browser test against the CLI
#   scripts/explorer.sh bench BUILD_WASM PAGE POSICAST   the redraw latency
set -euo pipefail
cd "$(dirname "$0")/.."
what=$1 build=$2 page=$3
start=$(date +%s)
took() { echo "explorer: $1 in $(( $(date +%s) - start )) s"; start=$(date +%s); }
case $what in
  build)
    export NODE_PATH=/usr/share/nodejs  # emcc's JS optimizer needs Debian's acorn
    [ -f "$build/build.ninja" ] || emcmake cmake -S web -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j "${JOBS:-2}" | grep -v '^\[' || true
    [ -f "$build/posicast.js" ] || { echo "explorer: the WebAssembly build failed"; exit 1; }
    took "posicast.js (emcc)"
    # npm packages into the build tree only, as the lock file pins them; again only when it changes.
    mkdir -p "$build/npm"
    if ! cmp -s web/package-lock.json "$build/npm/package-lock.json" || [ ! -d "$build/npm/node_modules" ]; then
      cp web/package.json web/package-lock.json "$build/npm/"
      (cd "$build/npm" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >/dev/null)
      took "npm packages (uplot, puppeteer-core)"
    fi
    node web/assemble.mjs "$build" "$page"
    took "the page (esbuild)" ;;
  test)
    node web/tests/explorer_test.mjs "$build" "$page" "$4" "$5"
    took "browser test" ;;
  bench)
    node web/tests/explorer_bench.mjs "$build" "$page" "$4" ;;
  *) echo "usage: $0 build|test|bench BUILD_WASM PAGE [POSICAST SHOTS]"; exit 2 ;;
esac
