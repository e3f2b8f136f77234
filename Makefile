# Everything a fresh machine needs: `make demo` and `make test` create .venv, install the pinned
# dependencies, build the ROS interfaces and run. Nothing outside the repository is touched.
# REQUIREMENTS: what `make env` installs (every version from constraints.txt): requirements-test.txt by default,
# requirements.txt for the programs without the test tools, requirements-bridge.txt on the bridge host (the Pi).
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
REQUIREMENTS ?= requirements-test.txt
REQUIREMENT_FILES := requirements-bridge.txt requirements.txt requirements-test.txt constraints.txt
PACKAGES := acme_common acme_kinematics acme_hw_bridge acme_sequencer acme_avc acme_description acme_recorder acme_ur acme_hmi
INTERFACE_SOURCES := $(wildcard src/acme_msgs/msg/*.msg src/acme_msgs/srv/*.srv src/acme_msgs/action/*.action) \
	src/acme_msgs/CMakeLists.txt src/acme_msgs/package.xml
ABS_VENV = $(abspath $(VENV))
UPSTREAM_INTERFACES := tf2_msgs ur_msgs ur_dashboard_msgs
UPSTREAM_SOURCES := $(shell find src/upstream_interfaces -type f)

.PHONY: env interfaces browser demo test bench bench-full run-benches constraints clean

env: $(VENV)/.installed $(VENV)/.interfaces $(VENV)/.upstream_interfaces $(VENV)/.avc_step

$(VENV)/.installed: $(REQUIREMENT_FILES) $(wildcard $(foreach p,$(PACKAGES),src/$(p)/setup.py src/$(p)/setup.cfg src/$(p)/pyproject.toml))
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r $(REQUIREMENTS) -c constraints.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
		$(foreach p,$(PACKAGES),-e src/$(p))
	touch $@

# $(call build_interfaces,NAME,SOURCE_DIR): configure, build and install a rosidl package into the venv.
define build_interfaces
	mkdir -p build
	AMENT_PREFIX_PATH=$(ABS_VENV) CMAKE_PREFIX_PATH=$(ABS_VENV) cmake -S $(2) \
		-B build/$(1) -DCMAKE_INSTALL_PREFIX=$(ABS_VENV) -DBUILD_TESTING=OFF \
		-DPython3_EXECUTABLE=$(ABS_VENV)/bin/python \
		-DCMAKE_PROJECT_INCLUDE=$(abspath tools/drop_missing_includes.cmake) > build/$(1)-cmake.log \
		|| { cat build/$(1)-cmake.log; exit 1; }
	cmake --build build/$(1) -j2 > build/$(1)-build.log || { tail -50 build/$(1)-build.log; exit 1; }
	cmake --install build/$(1) > build/$(1)-install.log
endef

# The interface package is a plain ament_cmake/rosidl package; here it installs into the venv.
$(VENV)/.interfaces: $(VENV)/.installed $(INTERFACE_SOURCES) tools/drop_missing_includes.cmake
	$(call build_interfaces,acme_msgs,src/acme_msgs)
	touch $@

# tf2_msgs, ur_msgs, ur_dashboard_msgs (not on PyPI): built from their upstream definitions
# (src/upstream_interfaces, COLCON_IGNOREd) only where the system lacks them; a package that imports
# from outside the venv (a sourced ROS install) is the system's, and is used as it is.
$(VENV)/.upstream_interfaces: $(VENV)/.installed $(UPSTREAM_SOURCES) tools/drop_missing_includes.cmake
	@set -e; for name in $(UPSTREAM_INTERFACES); do \
		if $(PY) -c "import importlib.util as u, sys; s = u.find_spec('$$name'); \
			sys.exit(0 if s and not s.origin.startswith(sys.prefix) else 1)" 2>/dev/null; then \
			echo "$$name: the system's"; \
		else \
			echo "$$name: building from src/upstream_interfaces/$$name"; \
			$(MAKE) --no-print-directory build-upstream-$$name; \
		fi; \
	done
	touch $@

build-upstream-%:
	$(call build_interfaces,$*,src/upstream_interfaces/$*)

interfaces: $(VENV)/.interfaces

# The AVC's compiled step (C through cffi, docs/avc-live.md): an extension module next to the
# acme_avc sources (installed editable); without it the pure-Python step runs.
AVC_STEP_SOURCES := $(wildcard src/acme_avc/acme_avc/cstep/*.c src/acme_avc/acme_avc/cstep/*.h src/acme_avc/acme_avc/cstep/*.py)
$(VENV)/.avc_step: $(VENV)/.installed $(AVC_STEP_SOURCES)
	$(PY) src/acme_avc/acme_avc/cstep/build.py
	touch $@

demo: env
	$(VENV)/bin/acme-cell

# The operator panel's browser tests drive Debian's chromium through its chromedriver (nothing downloaded at run time).
browser:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
		echo 'installing chromium and chromium-driver (apt-get) for the panel tests'; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver; \
	fi

# The suite's wall time is printed at its end (the target: 6 minutes on the 2-core machine).
test: env browser
	@start=$$(date +%s); $(PY) -m pytest tests; status=$$?; \
		echo "make test: $$(( $$(date +%s) - start )) s wall"; exit $$status

# make bench: every figure in about 15 minutes on 2 cores (the live AVC loop 6 x 20 s, a 150-hole memory job,
# the AVC plant set without its drilling runs or its sine sweep);
# make bench-full: the long runs the issues' figures quote (6 x 60 s, 1,000 holes, drilling and the sweep on the plant set).
bench: env browser
	@$(MAKE) --no-print-directory run-benches LIVE_LOOP_S=20 MEMORY_HOLES=150 AVC_PLANT_SET="--no-drilling --no-sweep"

bench-full: env browser
	@$(MAKE) --no-print-directory run-benches LIVE_LOOP_S=60 MEMORY_HOLES=1000 AVC_PLANT_SET=

run-benches:
	@set -e; for script in benchmarks/bench_*.py; do \
		case $$script in \
			*/bench_avc_live.py) args="--run-s $(LIVE_LOOP_S)";; \
			*/bench_sequencer.py) args="--big-holes $(MEMORY_HOLES)";; \
			*/bench_avc_robustness.py) args="$(AVC_PLANT_SET)";; \
			*) args="";; \
		esac; \
		echo "== $$script $$args"; $(PY) $$script $$args; \
	done

# constraints.txt afresh: requirements-test.txt resolved in a clean venv (newest versions; a few minutes), frozen.
constraints:
	rm -rf build/constraints-venv && mkdir -p build && python3 -m venv build/constraints-venv
	build/constraints-venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-test.txt
	build/constraints-venv/bin/python tools/freeze_constraints.py > constraints.txt
	rm -rf build/constraints-venv

clean:
	rm -rf build $(VENV)
