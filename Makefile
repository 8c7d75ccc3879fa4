# The commands the README gives a newcomer. Each one installs missing Debian packages (as root),
# configures and builds what it needs.

JOBS ?= $(shell nproc)
PY := /usr/bin/python3
TALUS := build/release/app/talus
SOURCES := $(shell find src app tests bench -name '*.cpp' -o -name '*.hpp' 2>/dev/null)

.PHONY: all deps build demo demo-drop test test-asan bench format format-check clean

all: build

deps:
	@tools/install-deps.sh

build/release/CMakeCache.txt: | deps
	cmake --preset release

build: deps build/release/CMakeCache.txt
	cmake --build --preset release -j $(JOBS)

demo: build
	$(TALUS) run examples/paper-chute.toml --out out/demo

# Five beads dropped on a plane: the contact law at a glance (bounce heights and restitution).
demo-drop: build
	$(TALUS) run examples/drop.toml --out out/demo-drop
	$(PY) tools/bounces.py out/demo-drop/trajectory.csv --particle 0 --radius 0.0015 --restitution 0.9

test: build
	ctest --preset release -j $(JOBS)

build/asan-ubsan/CMakeCache.txt: | deps
	cmake --preset asan-ubsan

test-asan: deps build/asan-ubsan/CMakeCache.txt
	cmake --build --preset asan-ubsan -j $(JOBS)
	ctest --preset asan-ubsan -j $(JOBS)

bench: build
	bench/run_bench.sh

format:
	@clang-format -i $(SOURCES)

format-check:
	@clang-format --dry-run --Werror $(SOURCES)

clean:
	rm -rf build out
