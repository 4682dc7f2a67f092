"""Planning: recipe expansion, plan enumeration, scoring and ranking. Pure: no I/O."""
