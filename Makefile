# SPDX-License-Identifier: Apache-2.0
# Front end for the CMake builds. `make check` is the README's test command and CI's.
#   make deps    install missing Debian packages and the pinned Python venv
#   make build   configure and build the Cortex-M4 tree (build/m4) and the host tree (build/host)
#   make check   deps + build + ctest, then the same tests in an ASan+UBSan build
#                (build/asan) and in a coverage build (build/cov) with the firmware/hal
#                floors, then the deterministic fuzz smoke run (build/fuzz)
#   make demo    the main job (see README): closed-loop ride demo, report/ (< 2 min)
#   make report  the full ride matrix (tools/ride-report --matrix full) into report/
#   make size    Cortex-M4 flash/RAM table and deepest stack
#   make flash   build the STM32F4 image and write it through an ST-Link (hal/stm32f4/README.md)
#   make flash-mil  the same for its MCU-in-the-loop image (hal/stm32f4/README.md)
#   make bench   deps + build, then tools/bench/run: instruction counts, sizes, plant and
#                closed-loop speed, the VM run and the full ride matrix into BENCHMARKS.md
#                (~16 min on 2 quiet cores; tools/bench/README.md)
#   make fuzz-smoke  libFuzzer targets (clang tree build/fuzz, fuzz/): a fixed seed and a
#                    fixed number of executions each (~10 s), fail on a finding
#   make fuzz        the same for FUZZ_SECONDS (default 600) each, random seed, growing corpus
BUILD   ?= build
HOST    := $(BUILD)/host
M4      := $(BUILD)/m4
ASAN    := $(BUILD)/asan
COV     := $(BUILD)/cov
VENV    := $(BUILD)/venv
JOBS    ?= $(shell nproc)
CMAKE_GEN := -G Ninja

.PHONY: all deps build host m4 check test sanitize coverage demo report size bench clean flash flash-mil
.PHONY: fuzz-build fuzz-smoke fuzz

all: build

deps:
	tools/deps/install $(VENV)

$(M4)/build.ninja:
	cmake -S . -B $(M4) $(CMAKE_GEN) -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake

$(HOST)/build.ninja:
	cmake -S . -B $(HOST) $(CMAKE_GEN) $(HOST_ARGS)

m4: $(M4)/build.ninja
	cmake --build $(M4) -j $(JOBS)

host: $(HOST)/build.ninja
	cmake --build $(HOST) -j $(JOBS)

build: m4 host

HOST_ARGS := -DCABSUSP_M4_BUILD_DIR=$(abspath $(M4)) -DCABSUSP_VENV=$(abspath $(VENV))
# The evidence builds rerun the host tests; the Cortex-M4 gates and the VM tests check
# no host code of their own, so they run once, in the plain tree.
EVIDENCE_TESTS := -LE 'vm|gates|qemu'

check: deps
	$(MAKE) build
	$(MAKE) test sanitize coverage fuzz-smoke

test:
	ctest --test-dir $(HOST) --output-on-failure -j $(JOBS)

$(ASAN)/build.ninja:
	cmake -S . -B $(ASAN) $(CMAKE_GEN) $(HOST_ARGS) -DCABSUSP_SANITIZE=ON

sanitize: $(ASAN)/build.ninja
	cmake --build $(ASAN) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(ASAN) --output-on-failure -j $(JOBS) $(EVIDENCE_TESTS)

$(COV)/build.ninja:
	cmake -S . -B $(COV) $(CMAKE_GEN) $(HOST_ARGS) -DCABSUSP_COVERAGE=ON -DCMAKE_BUILD_TYPE=Debug

coverage: $(COV)/build.ninja
	cmake --build $(COV) -j $(JOBS)
	find $(COV) -name '*.gcda' -delete
	ctest --test-dir $(COV) --output-on-failure -j $(JOBS) $(EVIDENCE_TESTS)
	tools/coverage-report $(COV)

demo: deps
	$(MAKE) build
	tools/demo $(HOST) report

report: deps
	$(MAKE) build
	tools/ride-report --matrix full --bus auto --build $(HOST) --out report

size: deps
	$(MAKE) m4
	tools/size-report $(M4)

flash: $(M4)/build.ninja
	cmake --build $(M4) -j $(JOBS) --target cabsusp-stm32f4
	hal/stm32f4/flash $(M4)/hal/stm32f4/cabsusp-stm32f4.elf

flash-mil: $(M4)/build.ninja
	cmake --build $(M4) -j $(JOBS) --target cabsusp-stm32f4-mil
	hal/stm32f4/flash $(M4)/hal/stm32f4/cabsusp-stm32f4-mil.elf

bench: deps
	$(MAKE) build
	tools/bench/run --build $(HOST) --m4 $(M4) --out BENCHMARKS.md

clean:
	rm -rf $(HOST) $(M4) $(ASAN) $(COV) $(FUZZ)

# ---- Fuzzing (fuzz/README.md): its own CMake tree built with clang and libFuzzer.
FUZZ          := $(BUILD)/fuzz
FUZZ_SECONDS  ?= 600
FUZZ_TARGETS  ?=

$(FUZZ)/build.ninja:
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ) $(CMAKE_GEN) $(HOST_ARGS) -DCABSUSP_FUZZ=ON

fuzz-build: $(FUZZ)/build.ninja
	cmake --build $(FUZZ) -j $(JOBS) --target fuzzers

fuzz-smoke: fuzz-build
	fuzz/run $(FUZZ) smoke $(FUZZ_TARGETS)

fuzz: fuzz-build
	fuzz/run $(FUZZ) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
