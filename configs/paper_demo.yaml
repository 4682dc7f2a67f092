# The demo of `make demo`: the paper's experiment (paper.yaml: its ten tasks, three maps, four
# construal methods, at most 20 plans a trial, every choice of the authors' code) at one seed
# instead of ten, on two mock servers in teleport motion: 120 trials in a couple of minutes.
# The seed is the first of the paper's, not one picked for its outcome. Every key is documented
# in harness/config.py.
extends: paper.yaml
name: paper-demo

grid:
  seeds: [0]

agent:
  motion: teleport

backend:
  kind: mock

experiment:
  out: ../results/demo
  workers: 2
