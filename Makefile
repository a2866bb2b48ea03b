# heavecomp — one command each for a fresh machine (Rust toolchain and Python ≥ 3.11 present):
#   make run     set up a virtualenv with heavecomp and run the main job: every thesis experiment
#                heavecomp can run, with results.json and report.html in reproduce-out/
#   make test    set up and run every test (Rust and Python)
#   make bench   the benchmarks (criterion, plus the per-solve QP statistics)
#   make wheel   the wheel a user installs with pip (abi3: every CPython >= 3.11), in dist/
#   make wheel-check  that wheel in a fresh virtualenv with no Rust on PATH: reproduce --quick, a smoke run
#   make screenshots  the report's first screen and two of its sections, as the browser test sees them, in docs/img
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: setup run test bench lint wheel wheel-check screenshots clean

# the extension is built by maturin in the open, so cargo's progress shows (pip would hide it)
setup:
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip "maturin>=1.5,<2"
	VIRTUAL_ENV=$(abspath $(VENV)) $(BIN)/maturin develop --release --extras test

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
	$(BIN)/python -m pip install -q "mypy>=2.5,<3"   # the series the annotations are checked with
	$(BIN)/python -m mypy.stubtest heavecomp._core   # the extension's type stubs match it
	$(BIN)/python -m mypy   # the package's annotations hold ([tool.mypy] in pyproject.toml)

wheel: setup
	rm -rf dist
	$(BIN)/maturin build --release --out dist

# no cargo, no rustc on PATH: what a user without a Rust toolchain has
NO_RUST_PATH := /usr/local/bin:/usr/bin:/bin
wheel-check: wheel
	rm -rf .venv-wheel wheel-out
	$(PY) -m venv .venv-wheel
	PATH=$(NO_RUST_PATH) sh -c '! command -v cargo && ! command -v rustc'   # really no Rust
	PATH=$(NO_RUST_PATH) .venv-wheel/bin/python -m pip install -q dist/heavecomp-*.whl
	cd /tmp && PATH=$(NO_RUST_PATH) $(CURDIR)/.venv-wheel/bin/heavecomp reproduce --quick --out $(CURDIR)/wheel-out
	grep -q "data:image/png" wheel-out/report.html   # the report has its figures
	cd /tmp && PATH=$(NO_RUST_PATH) $(CURDIR)/.venv-wheel/bin/python -c "import heavecomp; \
	    r = heavecomp.run(plant='hydraulic', controller='best', reference='case', case='a', duration_s=20, score_from_s=5); \
	    assert 0 < r.metrics.error_std_rev < 0.05, r.metrics; print('wheel smoke run:', r.metrics.error_std_rev, 'rev')"

screenshots: setup
	HEAVECOMP_SCREENSHOTS=$(CURDIR)/docs/img $(BIN)/python -m pytest -q tests/test_reproduce.py -k chromium

clean:
	rm -rf $(VENV) .venv-wheel target dist wheel-out
