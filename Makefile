# carepath: thin wrapper over the CMake presets. Quick start: `make demo`, `make test`.
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PRESET ?= release

.PHONY: all setup configure build demo test bench asan clean format

all: build

setup:
	@bash cmake/install-deps.sh

configure: setup
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	@build/bin/carepath info examples/environments/bungalow.json

test: build
	@ctest --preset $(PRESET) -j $(JOBS)

bench: build
	@build/bin/carepath-bench

asan: setup
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@ctest --preset asan -j $(JOBS)

format:
	@clang-format -i $$(git ls-files '*.hpp' '*.cpp')

clean:
	@rm -rf build build-debug build-asan
