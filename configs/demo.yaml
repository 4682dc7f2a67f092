# A small, quick condition on the embedded mock, for single trials, examples and tests: the
# harness's defaults, three of the paper's tasks on all three maps, every construal method, two
# seeds, at most 5 plans, in teleport motion (make demo runs paper_demo.yaml instead). Every key
# is documented in harness/config.py.
name: demo

data:
  clt_dir: ../../shared/clt-planning     # relative to this file; CLT_DATA overrides

grid:
  tasks: [oak sign, cake, dark oak boat]
  maps: [low, medium, high]
  construals: [none, direct, similarity, clustering]
  seeds: [0, 1]

trial:
  max_plans: 5

agent:
  motion: teleport

backend:
  kind: mock

experiment:
  out: ../results/demo
  workers: 2
