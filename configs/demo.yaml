# A small grid that runs end to end on the embedded mock in seconds: two tasks on the
# low map, every construal method, two seeds.
name: demo

data:
  clt_dir: ../../shared/clt-planning     # relative to this file; CLT_DATA overrides

grid:
  tasks: [oak sign, cake]
  maps: [low]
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
