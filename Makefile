# vs6d-sim — common tasks. `make help` lists them.
CARGO ?= cargo
# Through cargo, so the binary is found wherever cargo puts it (CARGO_TARGET_DIR, a
# workspace) and is rebuilt when the sources changed.
VS6D  := $(CARGO) run --release --quiet --

.PHONY: help build run test bench lint fmt figures golden all-scenarios report calibration-figures

help:
	@echo "make run     - build (release) and run the main job"
	@echo "make test    - the full test suite (what CI runs)"
	@echo "make bench   - print the cost of each piece of the simulation"
	@echo "make lint    - cargo fmt --check and clippy -D warnings"
	@echo "make figures - the paper tests and Sec. V experiments as Figs. 3-6, 8-9, results/figures/fig*_*.png"
	@echo "make report  - results/report.html: claims, runs, figures, sweeps, provenance (runs make figures first)"
	@echo "make golden  - rewrite the golden trajectories in tests/golden on purpose (--bless)"
	@echo "make all-scenarios - run every scenario in scenarios/ into results/"
	@echo "make calibration-figures - the online camera estimate of the uncalibrated scenarios, assets/readme/calibration_*.png"

build:
	$(CARGO) build --release

run:
	$(VS6D) run scenarios/test1_large_motion.toml

test:
	$(CARGO) test --release

bench:
	$(VS6D) bench

# The paper's tests, the ones with a figure (Figs. 3-6; Fig. 5 also from the found IBVS minimum), and the Sec. V experiments (Figs. 8-9).
PAPER := test1_large_motion test2_calibration_error test3_local_minima test3_found_local_minimum test4_decoupling
SEC5  := exp1_teach_execute exp2_tracking exp2_target_lost exp2_singularity exp2_table exp2_self_collision exp2_obstacle

# Runs a scenario only when its recordings are missing, then draws from the MCAP files.
figures:
	@for s in $(PAPER) $(SEC5); do \
		ls results/$$s/*.mcap >/dev/null 2>&1 || $(VS6D) run scenarios/$$s.toml || exit 1; \
		$(VS6D) plot results/$$s --out results/figures || exit 1; \
	done

# One page of everything in results/ (scenarios missing a recording are run first, as above).
report: figures
	$(VS6D) report results --out results/report.html

golden:
	$(VS6D) golden --bless

# The scenarios whose cameras are estimated online: the figures docs/findings.md shows.
CALIBRATION := uncalibrated_start uncalibrated_camera_moved test2_online_calibration

calibration-figures:
	@for s in $(CALIBRATION); do \
		$(VS6D) run scenarios/$$s.toml || exit 1; \
		$(VS6D) plot results/$$s --out assets/readme || exit 1; \
	done

# Every scenario file in scenarios/ (`vs6d-sim scenarios` lists them).
all-scenarios:
	@for s in $$($(VS6D) scenarios); do $(VS6D) run $$s || exit 1; done

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets --release -- -D warnings

fmt:
	$(CARGO) fmt --all
