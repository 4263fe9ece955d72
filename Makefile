# Top-level convenience targets. `make demo` and `make test` are all the set-up a fresh Debian 12 needs.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DSGES_NATIVE=ON

.PHONY: all deps configure build python demo test bench clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The Python module, in place: PYTHONPATH=$(BUILD_DIR)/python /usr/bin/python3 -c 'import sges'
python: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target sges_python sges_cli

demo: build
	bash scripts/demo.sh $(BUILD_DIR)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	bash bench/run_core_bench.sh $(BUILD_DIR)

clean:
	rm -rf $(BUILD_DIR)
