# The paper's experiment as its text describes it, where the authors' code differs: equation
# (1)-(2) scores, ingredients planned for an unpredicted item, found items kept, facts that
# win over every construal, items identified by colour and variant, a failed search recorded
# when a search ends, sightings filed under the map's locations, shortest A* routes. Compare
# with configs/paper.yaml (the authors' code).
extends: paper.yaml
name: paper-text

trial:
  scoring: paper
  expansion: paper

construal:
  direct_uses_facts: true
  direct_cumulative: true
  similarity_upper_triangle: false
  similarity_decimals: null
  clustering_strict_join: false
  clustering_keeps_beliefs: true

agent:
  identification: narrowed
  negative_facts: search
  location_lookup: map                   # a sighting goes to a location of the map
  astar: ours                            # "the A* algorithm": shortest paths on the coarse maze

knowledge:
  related_to: symmetric
