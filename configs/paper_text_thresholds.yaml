# The authors' code with the distance thresholds of the paper's worked example (section 3:
# 0.5 for the most concrete class, 0.8 for the superclass) instead of 0 / 0.8 / 1.0.
extends: paper.yaml
name: paper-thresholds-0.5-0.8

construal:
  similarity_thresholds: [0.5, 0.8, 1.0]
  clustering_thresholds: [0.5, 0.8, 1.0]
