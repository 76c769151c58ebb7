# Every target creates .venv and installs granum with its dev extras on first use,
# so a fresh clone needs nothing but `make test` or `make demo`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test demo case-reference bench validate lint clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# Two workers: most of the suite's time is compiling kernels (one per law combination, a
# single-threaded job), so two processes halve it; a test file stays on one worker, so the
# kernels its tests share are compiled once.
test: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadfile

validate: $(STAMP)
	$(BIN)/python -m pytest -q -m slow

# Soybeans poured into a box (docs/examples/soybean_box.md): ParaView output under out/.
demo: $(STAMP)
	$(BIN)/granum run examples/soybean_box.yaml --out out/soybean_box --overwrite

# Regenerate the case-file reference from the schema (a test checks it is current).
case-reference: $(STAMP)
	$(BIN)/python -m granum.case > docs/case-file.md

bench: $(STAMP)
	$(BIN)/python benchmarks/bed.py

lint: $(STAMP)
	$(BIN)/ruff check granum tests benchmarks examples

clean:
	rm -rf $(VENV) out build *.egg-info
