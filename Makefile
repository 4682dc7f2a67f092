# The two commands a newcomer runs are `make demo` and `make test`; each works on a fresh
# clone because both depend on the .venv target (`make setup`), which (re)creates the
# virtualenv whenever it is missing or older than pyproject.toml.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
SHARED ?= $(abspath ../shared)

# The authors' data and Malmo's schemas; override on the command line or in the environment.
export CLT_DATA       ?= $(SHARED)/clt-planning
export MALMO_XSD_PATH ?= $(SHARED)/malmo/Schemas

.PHONY: setup test demo sweep sweep-mock report bench clean

setup: $(VENV)

$(VENV): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[test]' \
		|| { touch -t 197001010000 $(VENV); exit 1; }
	touch $(VENV)

test: $(VENV)
	$(PY) -m pytest -q

demo: $(VENV)
	@echo "not yet available: the demo grid needs the trial loop and report (issue [G]); run 'make test' meanwhile"

sweep: $(VENV)
	@echo "not yet available: the paper grid against Malmo at localhost:9000 needs the trial loop and sweep (issue [G])"

sweep-mock: $(VENV)
	@echo "not yet available: the paper grid on mock servers needs the trial loop and sweep (issue [G])"

# The report of the paper grid's results (what `make sweep` writes), next to the paper's numbers;
# `make report RESULTS="results/a results/b"` reports several side by side.
RESULTS ?= results/paper

report: $(VENV)
	$(PY) -m harness report $(RESULTS) --compare-paper

bench: $(VENV)
	$(PY) benchmarks/astar.py
	$(PY) benchmarks/mission_build.py
	$(PY) benchmarks/mock_steps.py
	$(PY) benchmarks/plan_run.py
	$(PY) benchmarks/construal.py
	$(PY) benchmarks/paper_distances.py
	$(PY) benchmarks/report.py

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
