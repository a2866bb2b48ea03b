# heavecomp — one command each for a fresh machine (Rust toolchain and Python ≥ 3.11 present):
#   make run     set up a virtualenv with heavecomp and run the main job: every thesis experiment
#                heavecomp can run, with results.json and report.html in reproduce-out/
#   make test    set up and run every test (Rust and Python)
#   make bench   the benchmarks (criterion, plus the per-solve QP statistics)
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: setup run test bench lint clean

setup:
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[test]"

run: setup
	$(BIN)/heavecomp reproduce --out reproduce-out

test: setup
	cargo test --workspace --exclude heavecomp-py
	cargo build -q -p heavecomp-core --no-default-features   # the deployable core stays no_std
	$(BIN)/python -m pytest

bench:
	cargo bench -p heavecomp-core --bench controllers
	cargo bench -p heavecomp-core --bench predictors
	cargo bench -p heavecomp-sim --bench closed_loop
	cargo run --release -q -p heavecomp-core --example qp_stats

lint: setup
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets -- -D warnings
	$(BIN)/python -m pip install -q ruff
	$(BIN)/python -m ruff check python tests docs
	$(BIN)/python -m ruff format --check python tests docs
	$(BIN)/python -m pip install -q mypy
	$(BIN)/python -m mypy.stubtest heavecomp._core   # the extension's type stubs match it

clean:
	rm -rf $(VENV) target
