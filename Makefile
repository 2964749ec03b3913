# SPDX-License-Identifier: MIT
# predikcs: the front door. `make` builds everything into build/ (programs in build/bin/).
#   make demo    installs what it misses, builds, runs the main job: a quick simulated user study
#                (docs/study.md) into build/demo/fetch-paper/, its table printed, its figures
#                written, then the recommended preset's bars (build/demo/bars.md)
#   make study   the full simulated study (24 participants) and the replay of the real
#                recordings into build/study/; make study-sensitivity the sensitivity runs;
#                make study-golden rewrites the golden test's checksums (tests/study/golden/)
#   make test    installs what it misses, builds (release and ASan+UBSan), runs every test
#   make bench   the benchmarks; figures into build/bench/summary.json
#   make bench-original ORIGINAL=DIR [ORIGINAL_KCT=DIR2]  the authors' PrediKCS search (DIR: a
#                checkout of hri-ironlab/ros-predikcs) and PrediKCT (DIR2: of hri-ironlab/predikct)
#                built alone and measured beside ours on this machine
#   make bench-levers  what the three changes left that alter results would give at best (AVX-512)
#   make fuzz    the libFuzzer harnesses (clang, ASan+UBSan) for FUZZ_SECONDS each (default 60),
#                or until FUZZ_RUNS executions each if that comes first, FUZZ_JOBS of them at
#                once (default 1), only those matching FUZZ_ONLY (a regex; docs/testing.md);
#                make fuzz-coverage the line coverage of capi/ and core/ from their corpora
#   make config-doc  rewrites docs/c-api.md's parameter list from the configuration table
#                (capi/config/pks_config_table.h; test capi_doc_config_table checks it)
#   make install the C ABI (header, static library, CMake package, pkg-config) into PREFIX
#   make can-test  the CAN tests (protocol, link, SocketCAN on a real kernel's vcan: this host's,
#                or a Debian kernel under qemu); part of make test
#   make can-demo  the closed teleoperation loop on CAN, then its frames decoded
#   make embedded  the core and C ABI built for a Cortex-M7, run under qemu, compared bit for bit
#                with the host, measured into docs/embedded.md; its check is part of make test
#   make ros-demo  roscore, predikcs_node, the arm simulator and a scripted twist sequence; prints
#                what the arm did, leaves the bag in build/ros-demo/ (docs/ros.md)
#   make tune    tunes PrediKCS's reward weights offline (Ceres) and compares them with the
#                paper's on held-out scenarios: build/tune/report.json (docs/tuning.md)
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build/asan
# Not build/fuzz: that is the release tree's binary folder for the fuzz/ sources.
FUZZ_BUILD ?= build/clang-fuzz
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?= 0
FUZZ_JOBS ?= 1
FUZZ_ONLY ?= .
FUZZ_COV_BUILD ?= build/clang-cov
PREFIX ?= /usr/local
CMAKE_FLAGS ?=

.PHONY: all deps configure build test test-release test-asan test-fuzz fuzz fuzz-coverage install demo study profile profile-build profile-count bench-levers bench-ab bench-original \
	study-sensitivity \
	bench clean regen config-doc \
	can-test can-demo embedded tune ros-demo ros-jitter study-golden

all: build

deps:
	@tools/deps.sh build study

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# GCC 12's and clang 14's sanitizer runtimes loop on AddressSanitizer:DEADLYSIGNAL where the
# kernel randomises mmap with more than 28 bits (vm.mmap_rnd_bits = 32 on some kernels and CI
# runners); there the sanitized tests run with ASLR off (cmake/RunFuzzer.cmake does the same).
SAN_RUN = $(shell b=$$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo 0); \
	[ "$$b" -gt 28 ] && setarch $$(uname -m) -R true 2>/dev/null && echo setarch $$(uname -m) -R)

$(ASAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPKS_SANITIZE=ON -DPKS_BUILD_BENCH=OFF -DPKS_WERROR=ON $(CMAKE_FLAGS)

# The test builds treat warnings as errors (PKS_WERROR); `make`, `make demo` and `make install`
# do not, so that a user's build is never stopped by a warning of another compiler or CPU.
# The packages come first, so that configuring finds ROS, clang and the cross tools.
test-release: deps
	@tools/deps.sh test can embedded ros
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPKS_WERROR=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-asan: deps $(ASAN_BUILD)/CMakeCache.txt
	@tools/deps.sh test
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		$(SAN_RUN) ctest --output-on-failure -j $(JOBS) -LE no-asan

$(FUZZ_BUILD)/CMakeCache.txt:
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPKS_SANITIZE=ON -DPKS_FUZZ=ON \
		-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPKS_BUILD_BENCH=OFF -DPKS_WERROR=ON \
		-DPKS_CPU_VARIANTS=OFF $(CMAKE_FLAGS)

# Only the fuzzers are built there (target pks_fuzzers); each runs as a CTest test (label fuzz)
# over a working copy of its committed seed corpus, and prints executions and exec/s.
fuzz: deps $(FUZZ_BUILD)/CMakeCache.txt
	@tools/deps.sh test
	cmake -S . -B $(FUZZ_BUILD) -DPKS_FUZZ_SECONDS=$(FUZZ_SECONDS) -DPKS_FUZZ_RUNS=$(FUZZ_RUNS) > /dev/null
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target pks_fuzzers
	cd $(FUZZ_BUILD) || exit 1; rc=0; ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		ctest --output-on-failure -V -j $(FUZZ_JOBS) -L fuzz -R '$(FUZZ_ONLY)' > fuzz.log 2>&1 || rc=$$?; \
		grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|Test +#|tests passed|tests failed" fuzz.log; \
		[ $$rc -eq 0 ] || { tail -50 fuzz.log; echo "make fuzz: failed, full log in $(FUZZ_BUILD)/fuzz.log"; exit 1; }

# Line coverage (llvm-cov) of capi/, core/ and port/ reached by the corpora the last `make fuzz` left in
# $(FUZZ_BUILD)/fuzz-corpus: every input run once through the harnesses built with clang's
# source-based coverage (no sanitizers) in $(FUZZ_COV_BUILD). Report in $(FUZZ_COV_BUILD)/coverage.txt.
FUZZERS := fuzz_capi fuzz_config fuzz_can_decoders
fuzz-coverage: deps
	@tools/deps.sh test
	[ -f $(FUZZ_COV_BUILD)/CMakeCache.txt ] || cmake -S . -B $(FUZZ_COV_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
		-DPKS_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPKS_BUILD_BENCH=OFF \
		-DPKS_CPU_VARIANTS=OFF "-DCMAKE_C_FLAGS=-fprofile-instr-generate -fcoverage-mapping" \
		"-DCMAKE_CXX_FLAGS=-fprofile-instr-generate -fcoverage-mapping" \
		-DCMAKE_EXE_LINKER_FLAGS=-fprofile-instr-generate $(CMAKE_FLAGS)
	cmake --build $(FUZZ_COV_BUILD) -j $(JOBS) --target $(FUZZERS)
	cd $(FUZZ_COV_BUILD) && rm -f *.profraw && for f in $(FUZZERS); do \
		LLVM_PROFILE_FILE=$$f.profraw fuzzers/$$f -runs=0 $(CURDIR)/$(FUZZ_BUILD)/fuzz-corpus/$$f 2>&1 | tail -1 || exit 1; \
		done; llvm-profdata merge -o fuzz.profdata *.profraw && \
		llvm-cov report fuzzers/fuzz_capi -object fuzzers/fuzz_config -object fuzzers/fuzz_can_decoders \
			-instr-profile=fuzz.profdata -ignore-filename-regex='^/usr/|^$(CURDIR)/(robots|fuzz|tests|build)/' \
			> coverage.txt && cat coverage.txt

test-fuzz:
	$(MAKE) fuzz FUZZ_SECONDS=60 FUZZ_RUNS=0

test: test-release test-asan test-fuzz
	@echo "make test: all test suites passed"

can-test: build
	@tools/deps.sh can
	cd $(BUILD) && ctest --output-on-failure -L can

can-demo: build
	@tools/deps.sh can
	tests/can/run-can-kernel-tests.sh --build $(BUILD) --demo

# ROS 1 (docs/ros.md): the demo, and the loop-timing measurement behind docs/ros.md's jitter table.
ros-demo: build
	@tools/deps.sh ros
	cmake -S . -B $(BUILD) > /dev/null
	cmake --build $(BUILD) -j $(JOBS) --target pks_ros
	/usr/bin/python3 $(BUILD)/bin/pks-ros-demo --bin $(BUILD)/bin --out $(BUILD)/ros-demo

ROS_JITTER_SECONDS ?= 60
ros-jitter: build
	@tools/deps.sh ros
	cmake -S . -B $(BUILD) > /dev/null
	cmake --build $(BUILD) -j $(JOBS) --target pks_ros
	/usr/bin/python3 $(BUILD)/bin/pks-ros-jitter --bin $(BUILD)/bin --out $(BUILD)/ros-jitter --seconds $(ROS_JITTER_SECONDS)

# The firmware build is build/embedded (cross toolchain from tools/deps.sh embedded); the host
# twins and the instruction-counting qemu plugin come from the normal build.
embedded: build
	@tools/deps.sh embedded
	/usr/bin/python3 embedded/run.py --build $(BUILD)/embedded --host-bin $(BUILD)/bin \
		--plugin $(BUILD)/lib/pks-qemu-icount.so --jobs $(JOBS) --report docs/embedded.md --check-goals

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# The paper's study with 4 simulated participants, every controller of make study's fetch-paper
# run (the paper's seven, the executor's baselines and the recommended preset `predikcs`), then
# the preset's bars (~1 min on 2 cores after the build).
demo: build
	rm -rf $(BUILD)/demo
	$(BUILD)/bin/pks-study --scenario scenarios/study-fetch-paper.scenario --participants 4 \
		--out $(BUILD)/demo/fetch-paper
	/usr/bin/python3 tools/study/pks-study-bars $(BUILD)/demo
	@echo "make demo: 4 participants are too few for the bars' p < 0.05; make study runs 24 (docs/study.md)"

# The study of docs/study.md (issue 15): 24 participants on the paper's scenario at 10 and 100 Hz
# and on every held-out scenario, every controller (scenarios/study-*.scenario add the
# executor's baselines and the recommended preset to each), then the real recordings.
STUDY_SCENARIOS = fetch-paper fetch-paper-100hz heldout-mirrored heldout-novice
STUDY_PARTICIPANTS ?= 24
study: build
	for s in $(STUDY_SCENARIOS); do \
	  $(BUILD)/bin/pks-study --scenario scenarios/study-$$s.scenario --participants $(STUDY_PARTICIPANTS) \
	    --jobs $(JOBS) --out $(BUILD)/study/$$s || exit 1; \
	done
	$(BUILD)/bin/pks-replay $(wildcard ../shared/data/fetch-teleop/*.bag) --out $(BUILD)/study/replay
	/usr/bin/python3 tools/study/pks-study-bars $(BUILD)/study

# Rewrites tests/study/golden/ (the study_golden test's checksums) from a short run of this
# build: only after an intended change of results, then `make study` for docs/study.md.
study-golden: build
	/usr/bin/python3 tests/study/study_golden.py --study $(BUILD)/bin/pks-study --source . \
		--out $(BUILD)/study-golden --update

STUDY_SENSITIVITY = fetch-paper-alpha fetch-paper-reward fetch-paper-hysteresis fetch-cube-near fetch-cube-far fetch-paper-100hz
study-sensitivity: build
	for s in $(STUDY_SENSITIVITY); do \
	  $(BUILD)/bin/pks-study --scenario scenarios/$$s.scenario --out $(BUILD)/study/$$s || exit 1; \
	done

# Offline reward-weight tuning (docs/tuning.md): training on TUNE_TRAIN (tune-train-a and -b,
# the scenarios tuning/fetch.weights was tuned on; tune-train-c, written later, chose the
# recommended preset's law damping with pks-study and is not part of this run), then the
# held-out comparison (paper vs tuned weights) on scenarios/tune-heldout-*, into build/tune/
# (weights.txt, predikcs_reward_tuned.h, training.json, report.json). To adopt the result:
# cp build/tune/weights.txt tuning/fetch.weights; cp build/tune/predikcs_reward_tuned.h tuning/
TUNE_SEED ?= 1
TUNE_TRAIN ?= scenarios/tune-train-a.scenario scenarios/tune-train-b.scenario
tune: build
	$(BUILD)/bin/pks-tune $(foreach s,$(TUNE_TRAIN),--train $(s)) \
		$(foreach s,$(sort $(wildcard scenarios/tune-heldout-*.scenario)),--heldout $(s)) \
		--seed $(TUNE_SEED) --jobs $(JOBS) --out $(BUILD)/tune

bench: build
	@tools/deps.sh bench
	@mkdir -p $(BUILD)/bench
	$(BUILD)/bin/pks-bench-run $(BUILD)/bench
	$(BUILD)/bin/pks-bench-deadline $(BUILD)/bench
	$(BUILD)/bin/pks-bench-core-run $(BUILD)/bench

# The authors' PrediKCS search measured beside ours on this machine (docs/benchmarks.md, "The
# original measured on this machine"): ORIGINAL is a checkout of hri-ironlab/ros-predikcs,
# ORIGINAL_KCT of hri-ironlab/predikct (PrediKCT's decision); either or both.
# The three changes left that alter results, at their upper bound (docs/benchmarks.md, "What
# this says about the goal"): two worktrees of HEAD, built and alternated on core 1, ~2 min.
bench-levers:
	@tools/deps.sh build study bench
	tools/bench-core/levers.sh

# Two commits' search alternated on one core (docs/benchmarks.md, tools/bench-core/ab.sh):
# make bench-ab A=REV B=REV [PAIRS=10] [VARIANT=avx512].
PAIRS ?= 10
VARIANT ?= avx512
bench-ab:
	@[ -n "$(A)" ] && [ -n "$(B)" ] || { echo "make bench-ab A=REV B=REV [PAIRS=N] [VARIANT=baseline|avx2|avx512]"; exit 2; }
	@tools/deps.sh build study
	tools/bench-core/ab.sh $(A) $(B) $(PAIRS) $(VARIANT)

bench-original: build
	@[ -n "$(ORIGINAL)$(ORIGINAL_KCT)" ] || { echo "make bench-original ORIGINAL=DIR [ORIGINAL_KCT=DIR2]: DIR a checkout of https://github.com/hri-ironlab/ros-predikcs, DIR2 of https://github.com/hri-ironlab/predikct"; exit 2; }
	if [ -n "$(ORIGINAL)" ]; then PKS_BUILD=$(BUILD) tools/bench-original/run.sh $(ORIGINAL); fi
	if [ -n "$(ORIGINAL_KCT)" ]; then PKS_BUILD=$(BUILD) tools/bench-original/run-kct.sh $(ORIGINAL_KCT); fi

# Where the search's time goes, per part of a rollout step (docs/benchmarks.md): the bench built
# with debug information and without PIE into $(PROFILE_BUILD), sampled with perf's cpu-clock.
PROFILE_BUILD ?= build/profile
# The profile build: debug information, no PIE (sample addresses are the file's); an existing
# one is re-configured (a target added since is then known).
profile-build:
	@tools/deps.sh build study profile
	[ -f $(PROFILE_BUILD)/CMakeCache.txt ] && cmake $(PROFILE_BUILD) >/dev/null || cmake -S . -B $(PROFILE_BUILD) -DCMAKE_BUILD_TYPE=Release \
		-DCMAKE_C_FLAGS="-g -fno-omit-frame-pointer -fno-pie" -DCMAKE_CXX_FLAGS="-g -fno-omit-frame-pointer -fno-pie" \
		-DCMAKE_EXE_LINKER_FLAGS=-no-pie -DCMAKE_POSITION_INDEPENDENT_CODE=OFF $(CMAKE_FLAGS)
	cmake --build $(PROFILE_BUILD) -j $(JOBS) --target pks-bench-core pks-count-insns
profile: profile-build
	/usr/bin/python3 tools/bench-core/profile_lanes.py $(PROFILE_BUILD)/bin/pks-bench-core $(PROFILE_BUILD)/profile
# The same, plus the widest variant's instructions per arm and per cycle (single-stepped by
# pks-count-insns: ~5 more minutes; docs/benchmarks.md, "Instructions per arm").
profile-count: profile-build
	/usr/bin/python3 tools/bench-core/profile_lanes.py $(PROFILE_BUILD)/bin/pks-bench-core $(PROFILE_BUILD)/profile \
		--count $(PROFILE_BUILD)/bin/pks-count-insns

regen:
	/usr/bin/python3 robots/regen.py

config-doc: configure
	cmake --build $(BUILD) -j $(JOBS) --target pks-config-doc
	$(BUILD)/bin/pks-config-doc --write docs/c-api.md

clean:
	rm -rf $(BUILD)
