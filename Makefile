# predikcs: the front door. `make` builds everything into build/ (programs in build/bin/).
#   make demo    installs what it misses, builds, runs the main job
#   make test    installs what it misses, builds (release and ASan+UBSan), runs every test
#   make bench   the benchmarks; figures into build/bench/summary.json
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build/asan
CMAKE_FLAGS ?=

.PHONY: all deps configure build test test-release test-asan demo bench clean regen

all: build

deps:
	@tools/deps.sh build

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

$(ASAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPKS_SANITIZE=ON -DPKS_BUILD_BENCH=OFF $(CMAKE_FLAGS)

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-asan: deps $(ASAN_BUILD)/CMakeCache.txt
	@tools/deps.sh test
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		ctest --output-on-failure -j $(JOBS) -LE no-asan

test: test-release test-asan
	@echo "make test: all test suites passed"

demo: build
	$(BUILD)/bin/pks-demo

bench: build
	@tools/deps.sh bench
	@mkdir -p $(BUILD)/bench
	$(BUILD)/bin/pks-bench-run $(BUILD)/bench
	$(BUILD)/bin/pks-bench-core-run $(BUILD)/bench

regen:
	/usr/bin/python3 robots/regen.py

clean:
	rm -rf $(BUILD)
