"""General knowledge, the I/O side of the construals: ConceptNet and word vectors.

- :mod:`.uri`: ConceptNet URI normalisation and the authors' get_uri fallback;
- :mod:`.authors`: the authors' cached answers (conceptnet.xlsx);
- :mod:`.conceptnet_api` (with :mod:`.answer_cache`, :mod:`.ratelimit`): the /query client;
- :mod:`.dump`: the assertion dump; :mod:`.store`: the relation store both fill;
- :mod:`.levels`: direct retrieval levels as a networkx graph;
- :mod:`.vectors`, :mod:`.distances`: Numberbatch / GloVe vectors, cached cosine distances;
- :mod:`.download`: ``clt data fetch numberbatch``;
- :mod:`.build`: ``build_knowledge(world, map_name, config)`` -> :class:`harness.construal.Knowledge`.
"""
