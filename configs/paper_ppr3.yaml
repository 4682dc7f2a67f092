# The authors' code running the best 3 plans before re-planning (their main.py swept
# plans per re-plan over 1, 3 and 5; the paper reports 1).
extends: paper.yaml
name: paper-ppr3

trial:
  plans_per_replan: 3
