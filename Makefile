# Entry points: `make demo`, `make test`, `make build`, `make bench`, `make docs`, `make fuzz`.
# Every target installs what is missing first (Debian 12 packages, as root).
SHELL := /bin/bash
BUILD_DIR ?= build
# Debian's ROS Python modules are importable only by /usr/bin/python3: put /usr/bin first so a
# pyenv or virtualenv python on PATH is never picked by CMake, catkin or rostest.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export ROS_HOSTNAME ?= localhost
JOBS ?= $(shell nproc)

CORE_BUILD_DIR ?= build-core
FUZZ_SECONDS ?= 60

.PHONY: deps build test demo bench docs clean core-test fuzz study

deps:
	@scripts/install_deps.sh

# rosrun skips executables below <package source>/build/, and ROS's resource search follows
# links, so the package is shown to CMake and ROS as $(BUILD_DIR)/src/$(PACKAGE): a folder of
# links to the checkout's top-level entries (all but build/, build-core/, build-fuzz/ and results/). ROS then finds the
# executables in $(BUILD_DIR)/devel, and no link leads back into the build folder.
PACKAGE := multi_robot_guidance
PACKAGE_VIEW := $(BUILD_DIR)/src/$(PACKAGE)

build: deps
	@mkdir -p $(PACKAGE_VIEW)
	@find $(PACKAGE_VIEW) -mindepth 1 -maxdepth 1 -type l -delete
	@for entry in $(CURDIR)/*; do \
	  case "$${entry##*/}" in build|build-core|build-fuzz|results) ;; *) ln -s "$$entry" $(PACKAGE_VIEW)/ ;; esac; \
	done
	@if [ -f $(BUILD_DIR)/CMakeCache.txt ]; then \
	  cmake $(BUILD_DIR); \
	else \
	  cmake -S $(PACKAGE_VIEW) -B $(BUILD_DIR) -DPYTHON_EXECUTABLE=/usr/bin/python3 \
	    -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON; \
	fi
	cmake --build $(BUILD_DIR) -j$(JOBS)

# The ROS-free core, its tools and gtests built with plain CMake (no catkin, MRG_WITH_ROS=OFF),
# the way a ROS 2 port or a Python binding would use it; then the whole catkin package.
core-test: deps
	@if [ ! -f $(CORE_BUILD_DIR)/CMakeCache.txt ]; then \
	  cmake -S . -B $(CORE_BUILD_DIR) -DMRG_WITH_ROS=OFF -DCMAKE_BUILD_TYPE=Release; \
	fi
	cmake --build $(CORE_BUILD_DIR) --target tests -j$(JOBS)
	cd $(CORE_BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

test: core-test build
	cmake --build $(BUILD_DIR) --target tests -j$(JOBS)
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

demo: build
	BUILD_DIR=$(BUILD_DIR) scripts/demo.sh $(DEMO_ARGS)

# The browser study (docs/study.md) on the project's grid map; prints the participant and
# preview URLs. STUDY_ARGS go to roslaunch (e.g. STUDY_ARGS="port:=8081 host:=0.0.0.0").
study: build
	BUILD_DIR=$(BUILD_DIR) scripts/study.sh $(STUDY_ARGS)

bench: build
	BUILD_DIR=$(BUILD_DIR) scripts/bench.sh

# The parameter tables of docs/nodes.md and docs/tools.md and config/graph_builder.yaml,
# config/guidance.yaml from the parameter field lists (print_parameters); test_parameter_docs
# fails when they are out of date.
docs: build
	/usr/bin/python3 scripts/generate_parameter_docs.py \
	  --print-parameters $(BUILD_DIR)/devel/lib/$(PACKAGE)/print_parameters

# The libFuzzer targets of the readers (clang, ASan, UBSan; built in build-fuzz/), each run for
# FUZZ_SECONDS seconds; fails on any crash, hang, leak or sanitizer report (docs/fuzzing.md).
fuzz: deps
	scripts/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR) $(CORE_BUILD_DIR) build-fuzz
