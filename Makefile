# Convenience wrapper: every target installs what is missing, configures and builds build/.
BUILD ?= build
TYPE  ?= Release
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build run test bench sanitize clean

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

# Every test.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	bash tools/run-bench $(BUILD)

# The whole test suite under ASan+UBSan, in its own build tree.
sanitize:
	$(MAKE) test BUILD=build-asan TYPE=Debug CMAKE_FLAGS=-DEVO_SANITIZE=ON

clean:
	rm -rf $(BUILD) build-asan
