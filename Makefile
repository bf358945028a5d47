# vs6d-sim — common tasks. `make help` lists them.
CARGO ?= cargo
BIN   := target/release/vs6d-sim

.PHONY: help build run test bench lint fmt clean

help:
	@echo "make run     - build (release) and run the main job"
	@echo "make test    - the full test suite (what CI runs)"
	@echo "make bench   - print the cost of each piece of the simulation"
	@echo "make lint    - cargo fmt --check and clippy -D warnings"

build:
	$(CARGO) build --release

run: build
	$(BIN) robot --q 0,0,1.5708,0,0,0

test:
	$(CARGO) test --release

bench: build
	$(BIN) bench

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings

fmt:
	$(CARGO) fmt --all
