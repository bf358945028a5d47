# vs6d-sim — common tasks. `make help` lists them.
CARGO ?= cargo
BIN   := target/release/vs6d-sim

.PHONY: help build run test bench lint fmt figures golden all-scenarios

help:
	@echo "make run     - build (release) and run the main job"
	@echo "make test    - the full test suite (what CI runs)"
	@echo "make bench   - print the cost of each piece of the simulation"
	@echo "make lint    - cargo fmt --check and clippy -D warnings"
	@echo "make figures - the four paper tests as Figs. 3-6, results/figures/fig3_*.png ... fig6_*.png"
	@echo "make golden  - rewrite the golden trajectories in tests/golden on purpose (--bless)"
	@echo "make all-scenarios - run the four paper tests into results/"

build:
	$(CARGO) build --release

run: build
	$(BIN) run scenarios/test1_large_motion.toml

test:
	$(CARGO) test --release

bench: build
	$(BIN) bench

SCENARIOS := test1_large_motion test2_calibration_error test3_local_minima test4_decoupling

# Runs a scenario only when its recordings are missing, then draws from the MCAP files.
figures: build
	@for s in $(SCENARIOS); do \
		ls results/$$s/*.mcap >/dev/null 2>&1 || $(BIN) run scenarios/$$s.toml || exit 1; \
		$(BIN) plot results/$$s --out results/figures || exit 1; \
	done

golden: build
	$(BIN) golden --bless

all-scenarios: build
	@for s in $(SCENARIOS); do $(BIN) run scenarios/$$s.toml || exit 1; done

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets --release -- -D warnings

fmt:
	$(CARGO) fmt --all
