# Two commands do everything on a fresh clone: `make demo` and `make test`.
PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: venv demo test bench urdf clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	@command -v $(PY) >/dev/null 2>&1 || { echo "error: $(PY) not found (set PY=python3)"; exit 2; }
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: venv
	$(BIN)/nao-getup demo

test: venv
	$(BIN)/python -m pytest -q

bench: venv
	$(BIN)/nao-getup bench sim --json bench_sim.json

urdf: venv
	$(BIN)/python -m services.sim.urdf_gen --write

clean:
	rm -rf $(VENV) build *.egg-info
