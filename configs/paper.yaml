# The paper's experiment: 10 tasks x 3 map complexities x 4 construal methods x 10 seeds
# = 1,200 trials, with the authors' published choices (models/*.py, main.py of
# chrismcclurg/CLT-Planning). Every key is documented in harness/config.py.
name: paper

data:
  clt_dir: ../../shared/clt-planning     # relative to this file; CLT_DATA overrides

grid:
  tasks:                                 # random.seed(1); random.sample(id_item, 10)
    - diamond ore
    - orange stained glass
    - cake
    - jungle fence gate
    - dark oak boat
    - evoker spawn egg
    - redstone ore
    - oak sign
    - arrow of harming (instant damage ii)
    - potion of regeneration (0:22 - regeneration ii)
  maps: [low, medium, high]
  construals: [none, direct, similarity, clustering]
  seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]

trial:
  max_plans: 20
  plans_per_replan: 1
  max_expansions: 4
  scoring: authors                       # (1 - make/4)(1 - loc/18)(1 - level/3)
  make_penalty: false                    # authors' quirk: the make penalty is 0 at every depth
  expansion: authors                     # depth d+1 only while depth d has a plan; found items sought again

construal:
  similarity_thresholds: [0.0, 0.8, 1.0] # cosine distance per level (authors' code)
  clustering_thresholds: [0.0, 0.8, 1.0]
  direct_hops: [0, 1, 2]
  direct_uses_facts: false               # authors' quirk: direct retrieval ignores sightings
  direct_cumulative: false               # authors: level h = locations first reached at hop h
  similarity_upper_triangle: true        # authors: item i inherits only from items after it
  similarity_decimals: 3                 # authors: distances rounded to 3 decimals
  clustering_strict_join: true           # authors: join a centroid at d < t, predict at d <= t
  clustering_keeps_beliefs: false        # authors: only centroid predictions

knowledge:
  levels: authors                        # conceptnet.xlsx set*_lev0/1/2
  concepts: authors                      # conceptnet.xlsx id_uri
  related_to: outgoing                   # authors queried RelatedTo with start= only
  uri_fallback: characters               # authors' get_uri trimmed characters
  vectors: glove                         # set to numberbatch (+ vectors_path) for the paper's vectors

mission:
  world: built
  time_limit_ms: 600000
  ms_per_tick: 50
  placement: authors_exact               # their DrawItems and DrawBlocks as their code wrote them
  terrain: authors                       # their terrain edits (planks floors, fences, flowers...) drawn too

agent:
  motion: continuous
  route: listed
  search_seconds: 60
  identification: type                   # authors' process(): a seen type counts for every row of that type
  negative_facts: observation            # authors: a failed search at every observation before the item is seen
  location_lookup: authors               # authors' get_loc: all 18 locations, the last match wins
  astar: authors                         # authors' makePath: unit steps, squared-distance heuristic

backend:
  kind: malmo
  malmo: ["127.0.0.1:9000"]

experiment:
  out: ../results/paper
  workers: 1
