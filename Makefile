# pm_muscle: the two commands of the README, and a few more.
#   make reproduce  the main job: the whole paper on the simulator, report in pm_muscle_report/
#   make test       the whole test suite (lint, cores, nodes over topics, the colcon build)
#   make demo       a valve step on the simulator node over ROS topics, summarized
#   make bench      the benchmarks whose results the README reports
#   make calibrate  re-check the rig calibration against Table 1 and Tables 3-5 (docs/calibration.md)
#   make mutation   the mutation runner: does a test fail when one line changes? (MUTANTS=ID...)
# Each creates the virtual environment .venv from requirements.txt when it is missing, and
# installs the package into it (editable): .venv/bin/pm-muscle and the node executables.

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# The package itself, installed editable into the venv: .venv/bin/pm-muscle and the nodes.
EDITABLE := $(VENV)/.editable
# The peer the fits are tested and benchmarked against (requirements-peers.txt).
PEERS := $(VENV)/.peers
# The ROS 2 command line and launch (ros2 run/launch/param/topic/...), for the tests that drive
# the installed package as its users do: from a Jazzy install on PATH if there is one, else
# installed into the venv from ROS2_CLI_SOURCE when that folder exists (else those tests skip).
ROS2_CLI_SOURCE ?= ../shared/ros2-cli
ROS2_CLI := $(VENV)/.ros2-cli
# The compiled plant steps and the fits' linear filter, built in place so that this checkout
# runs as installed.
EXT_SUFFIX := $(shell $(PYTHON) -c \
	'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
COMPILED_SOURCES := pm_muscle_sim/model/_plant_steps.c pm_muscle_ident/core/_linear_filter.c
COMPILED := $(COMPILED_SOURCES:.c=$(EXT_SUFFIX))

# No process started from here may multicast DDS discovery on the machine's network; each run
# also claims a ROS domain ID of its own (pm_muscle_ident/session/isolation.py).
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export PYTHONPATH := $(CURDIR)$(if $(PYTHONPATH),:$(PYTHONPATH))
# Compiled bytecode goes under the venv, not beside the sources: every process the tests start
# would otherwise compile the package's modules again (0.1-0.3 s each, measured).
unexport PYTHONDONTWRITEBYTECODE
export PYTHONPYCACHEPREFIX := $(CURDIR)/$(VENV)/pycache

.PHONY: reproduce demo test bench calibrate mutation venv clean

REPORT ?= pm_muscle_report
# The suite runs on this many pytest-xdist workers: every test that starts nodes claims a
# ROS domain of its own, so workers never see each other's nodes (docs/tests.md).
TEST_WORKERS ?= 2

reproduce: $(STAMP) $(EDITABLE) $(COMPILED)
	$(VENV)/bin/pm-muscle reproduce --output $(REPORT)

demo: $(STAMP) $(EDITABLE) $(COMPILED)
	$(VENV)/bin/pm-muscle step


test: $(STAMP) $(EDITABLE) $(PEERS) $(ROS2_CLI) $(COMPILED)
	$(PY) -m pytest -ra -n $(TEST_WORKERS) --dist worksteal $(PYTEST_ARGS)

bench: $(STAMP) $(EDITABLE) $(PEERS) $(COMPILED)
	$(PY) benchmarks/run_all.py

calibrate: $(STAMP) $(EDITABLE) $(COMPILED)
	$(PY) scripts/calibrate.py

mutation: $(STAMP) $(EDITABLE) $(COMPILED)
	$(PY) scripts/mutation.py $(MUTANTS)

venv: $(STAMP) $(EDITABLE)

$(COMPILED) &: $(COMPILED_SOURCES) setup.py $(STAMP)
	$(PY) setup.py --quiet build_ext --inplace

$(ROS2_CLI): $(STAMP)
	@if command -v ros2 >/dev/null 2>&1; then echo "using $$(command -v ros2)"; \
	elif [ -x $(ROS2_CLI_SOURCE)/install ]; then $(ROS2_CLI_SOURCE)/install $(VENV); \
	else echo "no ros2 and no $(ROS2_CLI_SOURCE): the ros2 command-line tests will skip"; fi
	touch $@

$(EDITABLE): setup.py setup.cfg $(STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $@

$(PEERS): requirements-peers.txt $(STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-peers.txt
	touch $@

$(STAMP): requirements.txt
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11) and \
		"pm_muscle needs Python 3.11 (the ROS 2 Jazzy wheels are built for it)")'
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check pip==26.3
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $@

clean:
	rm -rf $(VENV) build install log .pytest_cache pm_muscle_sim/model/_plant_steps*.so \
		pm_muscle_ident/core/_linear_filter*.so \
		pm_muscle.egg-info
