# The two commands of the README: `make demo` and `make test`. Both set up
# the virtual environment on a fresh machine.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test verify bench studies clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/studytool run studies/quickstart.xlsx --out out

test: $(STAMP)
	$(BIN)/python -m pytest

verify: $(STAMP)
	$(BIN)/studytool verify

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

studies: $(STAMP)
	$(BIN)/python studies/make_studies.py

clean:
	rm -rf $(VENV) build dist *.egg-info
