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
	@echo
	@echo "== The paper's Figure 3 scenario: robot 25 -> 17, human 15 -> 6 (base map, then heated)"
	@build/bin/carepath plan examples/environments/bungalow.json --from 25 --to 17 --optimal
	@build/bin/carepath plan examples/environments/bungalow.json --from 25 --to 17 --human 15 --human-to 6 --optimal
	@mkdir -p build/demo
	@build/bin/carepath render examples/environments/bungalow.json --from 25 --to 17 -o build/demo/figure3_base.svg
	@build/bin/carepath render examples/environments/bungalow.json --from 25 --to 17 --human 15 --human-to 6 -o build/demo/figure3_heated.svg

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
