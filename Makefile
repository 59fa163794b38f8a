# Two commands on a fresh machine: `make demo` (set up, run the paper's static scenario)
# and `make test` (set up, run the test suite). Everything lives in .venv.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench paper setup graphviz replay-tools cxx clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	@# Byte-compile the package once, so that no run pays for it (also where the environment
	@# sets PYTHONDONTWRITEBYTECODE, which stops Python from writing what it compiles).
	$(BIN)/python -m compileall -q sass_bt planners >/dev/null
	touch $(STAMP)

setup: $(STAMP)

# Graphviz renders tree diagrams to SVG/PNG; install it where apt-get can (Debian/Ubuntu).
graphviz:
	@command -v dot >/dev/null 2>&1 || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    (apt-get update -qq && apt-get install -y -qq graphviz >/dev/null) || \
	      echo "note: could not install graphviz; SVG uses the built-in renderer"; \
	  else \
	    echo "note: install Graphviz for PNG tree diagrams: sudo apt-get install graphviz"; \
	  fi; }

# The C++ node header (sass tree export --cpp-header) is compiled by the tests with g++.
cxx:
	@command -v g++ >/dev/null 2>&1 || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    (apt-get update -qq && apt-get install -y -qq g++ >/dev/null) || \
	      echo "note: could not install g++; the C++ header compile test is skipped"; \
	  else \
	    echo "note: for the C++ header compile test: sudo apt-get install g++"; \
	  fi; }

# The replay's browser test drives Debian's Chromium; MP4 animations go through ffmpeg.
replay-tools:
	@command -v chromium >/dev/null 2>&1 && command -v ffmpeg >/dev/null 2>&1 || { \
	  if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y -qq chromium ffmpeg >/dev/null) || \
	      echo "note: could not install chromium/ffmpeg; the browser test is skipped, no MP4"; \
	  else \
	    echo "note: for the browser test and MP4: sudo apt-get install chromium ffmpeg"; \
	  fi; }

demo: $(STAMP)
	$(BIN)/sass run scenarios/static.yaml --out runs/static

test: $(STAMP) graphviz replay-tools cxx
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check sass_bt planners tests benchmarks
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py

clean:
	rm -rf $(VENV) runs

# The paper's evaluation: every experiment of SPEC §7, its figures and the report.
PAPER_OUT ?= docs/results

paper: $(STAMP)
	$(BIN)/sass experiment run scenarios/experiments/paper.yaml --out $(PAPER_OUT)
	$(BIN)/sass experiment plot $(PAPER_OUT)
	$(BIN)/sass experiment report $(PAPER_OUT)
