# Front end for the CMake builds. `make check` is the README's test command and CI's.
#   make deps    install missing Debian packages and the pinned Python venv
#   make build   configure and build the Cortex-M4 tree (build/m4) and the host tree (build/host)
#   make check   deps + build + ctest
#   make demo    the main job (see README)
#   make size    Cortex-M4 flash/RAM table and deepest stack
BUILD   ?= build
HOST    := $(BUILD)/host
M4      := $(BUILD)/m4
VENV    := $(BUILD)/venv
JOBS    ?= $(shell nproc)
CMAKE_GEN := -G Ninja

.PHONY: all deps build host m4 check demo size clean

all: build

deps:
	tools/deps/install $(VENV)

$(M4)/build.ninja:
	cmake -S . -B $(M4) $(CMAKE_GEN) -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake

$(HOST)/build.ninja:
	cmake -S . -B $(HOST) $(CMAKE_GEN) -DCABSUSP_M4_BUILD_DIR=$(abspath $(M4)) \
	      -DCABSUSP_VENV=$(abspath $(VENV))

m4: $(M4)/build.ninja
	cmake --build $(M4) -j $(JOBS)

host: $(HOST)/build.ninja
	cmake --build $(HOST) -j $(JOBS)

build: m4 host

check: deps
	$(MAKE) build
	ctest --test-dir $(HOST) --output-on-failure -j $(JOBS)

demo: deps
	$(MAKE) build
	tools/demo $(HOST)

size: deps
	$(MAKE) m4
	tools/size-report $(M4)

clean:
	rm -rf $(HOST) $(M4)
