"""Search: the state lattice, successor sets, heuristics and the planning engines."""
