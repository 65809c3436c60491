# posicast: `make demo` runs the main job, `make test` runs the tests. Each installs the missing
# Debian packages first (scripts/install-deps.sh), then configures and builds in Release.
BUILD      ?= build
ASAN_BUILD ?= build-asan
WASM_BUILD ?= build-wasm
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

.PHONY: all deps configure build test demo sanitize bench clean fuzz fuzz-ci soak format format-check \
        explorer explorer-test explorer-bench

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The whole test suite again under AddressSanitizer + UndefinedBehaviorSanitizer (the benchmarks,
# which have no tests, are not built there).
sanitize: deps
	@cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPOSICAST_SANITIZE=ON -DPOSICAST_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

# Benchmarks beside numpy, scipy, numba and Octave (installs those first), then how far each chain
# peer's plant drifts over 10^9 samples (bench/plant_drift): docs/performance.md.
bench: build
	@scripts/install-deps.sh python3-scipy python3-numba python3-mpmath octave octave-control
	@bench/compare
	@bench/compare_resonance
	@bench/plant_drift
	@bench/identify_compare

# Fuzzing with libFuzzer under ASan + UBSan (clang; in build-fuzz/): tests/fuzz/README.md.
# make fuzz: every target for FUZZ_SECONDS; make fuzz-ci: 1e5 runs (at most 120 s) each, for CI;
# make soak: SOAK_SAMPLES samples through the real-time chain against the exact path.
FUZZ_SECONDS ?= 120
SOAK_SAMPLES ?= 1e9

fuzz:
	@scripts/install-deps.sh clang libclang-rt-14-dev
	@JOBS=$(JOBS) tests/fuzz/run.sh fuzz $(FUZZ_SECONDS)

fuzz-ci:
	@scripts/install-deps.sh clang libclang-rt-14-dev
	@JOBS=$(JOBS) tests/fuzz/run.sh ci

soak:
	@scripts/install-deps.sh clang libclang-rt-14-dev
	@JOBS=$(JOBS) tests/fuzz/run.sh soak $(SOAK_SAMPLES)

# The C and C++ sources in .clang-format's style (Debian's clang-format 14): make format rewrites
# them, make format-check (run by .ci/run) fails on any difference.
FORMAT_FILES = git ls-files '*.c' '*.h' '*.cpp' '*.hpp'

format:
	@scripts/install-deps.sh clang-format
	@$(FORMAT_FILES) | xargs clang-format -i

format-check:
	@scripts/install-deps.sh clang-format
	@$(FORMAT_FILES) | xargs clang-format --dry-run --Werror && echo "format: ok"

# The explorer (docs/explorer.md): posicast compiled to WebAssembly by Debian's emscripten (in
# build-wasm/), the page out/explorer/index.html; explorer-test checks it in headless chromium
# against $(BUILD)/posicast (run by .ci/run), explorer-bench measures its redraw latency. Only
# these targets install emscripten, esbuild and chromium.
EXPLORER_PAGE = out/explorer/index.html

explorer:
	@scripts/install-deps.sh emscripten esbuild
	@JOBS=$(JOBS) scripts/explorer.sh build $(WASM_BUILD) $(EXPLORER_PAGE)

explorer-test: build explorer
	@scripts/install-deps.sh chromium
	@scripts/explorer.sh test $(WASM_BUILD) $(EXPLORER_PAGE) $(BUILD)/posicast out/explorer/screenshots

explorer-bench: build explorer
	@scripts/install-deps.sh chromium
	@scripts/explorer.sh bench $(WASM_BUILD) $(EXPLORER_PAGE) $(BUILD)/posicast

demo: build explorer
	@scripts/demo.sh $(BUILD)/posicast

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(WASM_BUILD) out
