# carepath: thin wrapper over the CMake presets. Quick start: `make demo`, `make test`.
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PRESET ?= release

.PHONY: all setup configure build demo test bench asan clean format format-check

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
	@build/bin/carepath render examples/environments/bungalow.json --from 25 --to 17 --human 15 --human-to 6 --panels -o build/demo/figure3_panels.svg
	@echo
	@echo "== The evaluation's mission (Section 3): tasks 3 6 9 12 16 24 29 and end 22, ordered from start node 5"
	@build/bin/carepath mission examples/environments/bungalow.json --start 5 --mission paper_evaluation
	@echo
	@echo "== One episode, narrated (profile paper, validation on at every step, uncertainty 0.3)"
	@build/bin/carepath simulate examples/environments/bungalow.json --uncertainty 0.3 --episodes 0 --trace 5
	@echo
	@echo "== Table 1 again: york2022 (the original code's behaviour, validation off as in its evaluation), 2000 episodes per level"
	@build/bin/carepath simulate examples/environments/bungalow.json --profile york2022 --episodes 2000 --out build/demo/table1_york2022
	@echo "(At 2000 episodes the committed code's shared safe list still has entries for most episodes of some levels;"
	@echo " the original's 25 000-episode runs spent only their first few thousand so. The full campaign agrees at every"
	@echo " level: docs/reproduction.md.)"
	@echo
	@echo "== The same campaign as the paper meant it: profile paper, Algorithm 1's validation at every step, 2000 episodes per level"
	@build/bin/carepath simulate examples/environments/bungalow.json --episodes 2000 --out build/demo/table1_paper
	@echo
	@echo "Pictures: build/demo/figure3_base.svg, figure3_heated.svg, table1_york2022/success.svg, table1_paper/success.svg"
	@echo "The full campaign (11 x 25000 episodes): build/bin/carepath simulate examples/environments/bungalow.json --out DIR"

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

# Fails, naming each file and line, where the sources differ from clang-format's output (.ci/run runs it).
format-check:
	@clang-format --dry-run --Werror $$(git ls-files '*.hpp' '*.cpp')

clean:
	@rm -rf build build-debug build-asan
