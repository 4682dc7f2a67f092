"""General knowledge: ConceptNet relations (API client with cache, assertion dumps), URI normalisation, word vectors (issue [E])."""
