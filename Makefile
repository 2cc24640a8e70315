# Entry points: `make demo`, `make test`, `make build`, `make bench`.
# Every target installs what is missing first (Debian 12 packages, as root).
SHELL := /bin/bash
BUILD_DIR ?= build
# Debian's ROS Python modules are importable only by /usr/bin/python3: put /usr/bin first so a
# pyenv or virtualenv python on PATH is never picked by CMake, catkin or rostest.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_HOSTNAME ?= localhost
JOBS ?= $(shell nproc)

.PHONY: deps build test demo bench clean

deps:
	@scripts/install_deps.sh

build: deps
	cmake -S . -B $(BUILD_DIR) -DPYTHON_EXECUTABLE=/usr/bin/python3 \
	  -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON
	cmake --build $(BUILD_DIR) -j$(JOBS)

test: build
	cmake --build $(BUILD_DIR) --target tests -j$(JOBS)
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

demo: build
	scripts/demo.sh $(DEMO_ARGS)

bench: build
	scripts/bench.sh

clean:
	rm -rf $(BUILD_DIR)
