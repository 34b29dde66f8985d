# Convenience wrapper: every target installs what is missing, configures and builds build/.
BUILD ?= build
TYPE  ?= Release
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?=
# The sanitizer tree, the fuzzing time per target (s); see docs/reliability.md.
ASAN_BUILD ?= build-asan
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build run test unit bench bench-counts bench-publish sanitize fuzz clean

all: build

deps:
	@bash tools/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(TYPE) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job.
run: build
	bash tools/run-main $(BUILD)

# Every test, as CI runs it: the suite on the normal build, the suite again under ASan+UBSan,
# then each fuzzer for FUZZ_SECONDS.
test: unit sanitize fuzz

# The suite on the normal build only (ctest in $(BUILD)).
unit: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The benchmark programs' figures (bench/README.md says how to read them).
bench: build
	bash tools/run-bench $(BUILD)

# Instruction counts of the hot paths under callgrind (bench/counts), which load does not move.
bench-counts: build
	bash bench/counts --build $(BUILD)

# Runs the benchmarks NAMES (default all), saves their output in bench/results/ and
# regenerates bench/README.md's tables from it (bench/publish, bench/tables.py).
NAMES ?=
bench-publish: build
	bash bench/publish --build $(BUILD) $(NAMES)

# The whole test suite under ASan+UBSan, in its own build tree: -O1 with debug info, no
# benchmarks (it shares nothing with the normal build, so it builds only what the tests run).
sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 -DEVO_SANITIZE=ON \
	  -DEVO_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ctest --output-on-failure -j $(JOBS)

# Every libFuzzer target for FUZZ_SECONDS, in build-fuzz/ (clang): tools/fuzz.
fuzz: deps
	bash tools/fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) build-fuzz
