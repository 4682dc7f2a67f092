# The authors' code running the best 5 plans before re-planning (their main.py swept
# plans per re-plan over 1, 3 and 5; the paper reports 1).
extends: paper.yaml
name: paper-ppr5

trial:
  plans_per_replan: 5
