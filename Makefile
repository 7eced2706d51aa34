# energy_dwa_local_planner — the two commands of the README (make demo, make test) and helpers.
# Every target installs what is missing first (deps/debian-packages.txt), so a fresh Debian 12
# machine needs nothing else. The catkin workspace lives in .build/ (ignored by git).
SHELL := /bin/bash
# ROS 1's Python tools (catkin, rostest, dynamic_reconfigure's generator) need Debian's
# /usr/bin/python3 with its modules, whatever python3 comes first on the caller's PATH.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHON := /usr/bin/python3
export ROS_HOSTNAME := localhost
export EDWA_ROOT := $(CURDIR)
JOBS ?= $(shell nproc)
export JOBS

.PHONY: all deps build test demo bench movebase_bench movebase_cycle load_worth sweep soak rviz-screenshot clean help

all: build

help:
	@echo "make demo   install what is missing, build, run the main demonstration"
	@echo "make test   install what is missing, build, run every test (gtest and rostest)"
	@echo "make bench  install what is missing, build, run every benchmark and refresh report/ (BENCH_JOBS, default nproc)"
	@echo "make movebase_bench  the planners inside the real move_base (report/movebase.*; MOVEBASE_REPEAT, default 2)"
	@echo "make movebase_cycle  move_base's full cycle with the mlp critic beside dwa_local_planner, warehouse (report/movebase_cycle/; ~6 min)"
	@echo "make load_worth  what knowing the load is worth (report/load_worth.*; LOAD_WORTH_REPEAT, default 2; LOAD_WORTH_JOBS, default nproc)"
	@echo "make sweep  the energy-time sweep that picks energy_scale, then its check in move_base (report/sweep.*; SWEEP_JOBS, default 1)"
	@echo "make soak   the lab's six attempts back to back through move_base, memory and CPU sampled (report/soak.*; SOAK_MIN sim minutes, default 30; SOAK_PORT, default 11900); not in make test"
	@echo "make build  install what is missing and build the catkin workspace in .build/"
	@echo "make rviz-screenshot  install rviz and Xvfb, build, retake doc/rviz_move_base.png"
	@echo "make clean  remove .build/"

deps:
	@scripts/install_deps.sh

build: deps
	@scripts/build.sh

test: build
	@scripts/run_tests.sh

demo: build
	@scripts/run_demo.sh

bench: build
	@scripts/run_bench.sh

movebase_bench: build
	@$(PYTHON) scripts/movebase_bench.py

# move_base's full control cycle with the mlp energy critic (issue 15, item 1), dwa_local_planner at
# its default sampling beside it in the same run; best on an otherwise idle machine.
movebase_cycle: build
	@mkdir -p report/movebase_cycle
	@$(PYTHON) scripts/movebase_bench.py --worlds warehouse --variants dwa-default,E-mlp -j 1 --out-dir report/movebase_cycle

# What knowing the load is worth (issue 12, item 3): the symmetric and graded load cases headless,
# then the report. About 25 min on a free core with 2 seeds (50 on a busy one).
# LOAD_WORTH_JOBS: cases at once (default: the core count; the same report whatever the count).
LOAD_WORTH_REPEAT ?= 2
LOAD_WORTH_JOBS ?= $(shell nproc)
load_worth: build
	@.build/ws/devel/lib/energy_dwa_local_planner/load_worth -j $(LOAD_WORTH_JOBS) --repeat $(LOAD_WORTH_REPEAT) --variants E-nominal,E,E-oracle,E-norm,E-oracle-norm
	@$(PYTHON) scripts/load_worth_report.py --json report/load_worth.json

# The energy-time sweep (scripts/sweep.py): energy_scale for E and E0's weights headless, the pick
# then checked in the real move_base (ROS master ports from SWEEP_PORT, default 11800).
sweep: build
	@$(PYTHON) scripts/sweep.py -j $(or $(SWEEP_JOBS),1) --confirm-movebase --port $(or $(SWEEP_PORT),11800)

# The soak (issue 16, item 5; not part of make test): one launch of the real move_base stack, the
# lab's six attempts back to back for at least SOAK_MIN sim minutes (whole missions), every goal's
# end state and every section's energy checked, memory and CPU of each node sampled from /proc
# (scripts/soak.py; report/soak.*). About 20-30 min wall for 30 sim minutes.
SOAK_MIN ?= 30
SOAK_PORT ?= 11900
soak: build
	@SOAK_FROM_MAKE=1 $(PYTHON) scripts/soak.py --minutes $(SOAK_MIN) --port $(SOAK_PORT)

# rviz and Xvfb come from their own list (deps/debian-packages-rviz.txt): nothing else needs them.
rviz-screenshot: build
	@scripts/rviz_screenshot.sh

clean:
	rm -rf .build
