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

.PHONY: setup test test-install demo sweep sweep-mock report bench mutate clean

setup: $(VENV)

$(VENV): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[test]' \
		|| { touch -t 197001010000 $(VENV); exit 1; }
	touch $(VENV)

# In two processes (pytest-xdist; the tests that start Ray share one): the free clock's real-time
# walks and the sweeps' waits overlap the rest. TEST_WORKERS=0 runs it in one process.
test: $(VENV)
	$(PY) -m pytest -q -n $(or $(TEST_WORKERS),2) --dist loadgroup

# `pip install .` (not editable) into a fresh virtualenv, then clt run from outside the checkout
# (tests/test_install.py, marked slow: plain `make test` leaves it out).
test-install: $(VENV)
	$(PY) -m pytest -q -m slow tests/test_install.py

# The demo (configs/paper_demo.yaml: the paper's grid at one seed) on mock servers the harness
# starts itself, then its report.
demo: $(VENV)
	$(PY) -m harness --log-level WARNING sweep --config configs/paper_demo.yaml --out results/demo
	$(PY) -m harness --log-level WARNING report results/demo

# The paper's grid against real Malmo clients (backend.malmo in configs/paper.yaml, default
# 127.0.0.1:9000; one worker per client listed: WORKERS=N).
WORKERS ?= 1
sweep: $(VENV)
	mkdir -p results && echo results/paper > results/.last_sweep
	$(PY) -m harness sweep --config configs/paper.yaml --backend malmo --workers $(WORKERS) --out results/paper

# The same grid on mock servers, one per worker, in teleport motion.
sweep-mock: $(VENV)
	mkdir -p results && echo results/paper-mock > results/.last_sweep
	$(PY) -m harness --log-level WARNING sweep --config configs/paper.yaml --backend mock --motion teleport \
		--workers $(or $(MOCK_WORKERS),2) --out results/paper-mock

# The report of the last sweep started by `make sweep` or `make sweep-mock` (they note it in
# results/.last_sweep), next to the paper's numbers; RESULTS="results/a results/b" reports several
# result directories side by side.
RESULTS ?= $$(cat results/.last_sweep 2>/dev/null || echo results/paper)

report: $(VENV)
	$(PY) -m harness --log-level WARNING report $(RESULTS) --compare-paper --census

bench: $(VENV)
	$(PY) benchmarks/astar.py
	$(PY) benchmarks/authors_astar.py
	$(PY) benchmarks/location_lookup.py
	$(PY) benchmarks/mission_build.py
	$(PY) benchmarks/mock_steps.py
	$(PY) benchmarks/plan_run.py
	$(PY) benchmarks/plan_cycle.py
	$(PY) benchmarks/oracle_search.py
	$(PY) benchmarks/record_cost.py
	$(PY) benchmarks/construal.py
	$(PY) benchmarks/paper_distances.py
	$(PY) benchmarks/report.py

# Mutation testing (mutmut, the dev extra) of the pure and decisive modules, group by group
# (tests/mutation/groups.toml; GROUPS="planning config" runs some), niced: the machine is shared.
# Scores go to .mutation/scores.md, the mutants no test killed to .mutation/survivors.txt.
GROUPS ?=
MUTATE_JOBS ?= 2
$(VENV)/.dev: pyproject.toml | $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev]'
	touch $@

mutate: $(VENV)/.dev
	nice -n 15 $(PY) tests/mutation/run.py --jobs $(MUTATE_JOBS) $(GROUPS)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis .mutation build *.egg-info
