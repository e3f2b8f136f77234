# Everything a fresh machine needs: `make demo` and `make test` create .venv, install the pinned
# dependencies, build the ROS interfaces and run. Nothing outside the repository is touched.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
PACKAGES := acme_kinematics acme_hw_bridge acme_sequencer acme_avc acme_description acme_hmi
INTERFACE_SOURCES := $(wildcard src/acme_msgs_py/msg/*.msg src/acme_msgs_py/srv/*.srv \
	src/acme_msgs_py/action/*.action src/acme_msgs_py/acme_msgs_py/*.py) \
	src/acme_msgs_py/CMakeLists.txt src/acme_msgs_py/package.xml $(wildcard config/*.yaml)
ABS_VENV = $(abspath $(VENV))

.PHONY: env interfaces browser demo test bench clean

env: $(VENV)/.installed $(VENV)/.interfaces

$(VENV)/.installed: requirements.txt $(wildcard $(foreach p,$(PACKAGES),src/$(p)/setup.py src/$(p)/setup.cfg src/$(p)/pyproject.toml))
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
		$(foreach p,$(PACKAGES),-e src/$(p))
	touch $@

# The interface package is a plain ament_cmake/rosidl package; here it installs into the venv.
$(VENV)/.interfaces: $(VENV)/.installed $(INTERFACE_SOURCES) tools/drop_missing_includes.cmake
	mkdir -p build
	AMENT_PREFIX_PATH=$(ABS_VENV) CMAKE_PREFIX_PATH=$(ABS_VENV) cmake -S src/acme_msgs_py \
		-B build/acme_msgs_py -DCMAKE_INSTALL_PREFIX=$(ABS_VENV) -DBUILD_TESTING=OFF \
		-DPython3_EXECUTABLE=$(ABS_VENV)/bin/python \
		-DCMAKE_PROJECT_INCLUDE=$(abspath tools/drop_missing_includes.cmake) > build/cmake.log \
		|| { cat build/cmake.log; exit 1; }
	cmake --build build/acme_msgs_py -j2 > build/build.log || { tail -50 build/build.log; exit 1; }
	cmake --install build/acme_msgs_py > build/install.log
	touch $@

interfaces: $(VENV)/.interfaces

demo: env
	$(VENV)/bin/acme-cell

# The operator panel's browser tests drive Debian's chromium through its chromedriver (nothing downloaded at run time).
browser:
	@if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then \
		echo 'installing chromium and chromium-driver (apt-get) for the panel tests'; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver; \
	fi

test: env browser
	$(PY) -m pytest tests

bench: env
	@set -e; for script in benchmarks/bench_*.py; do echo "== $$script"; $(PY) $$script; done

clean:
	rm -rf build $(VENV)
