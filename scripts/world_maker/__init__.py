"""scripts/make_worlds.py's parts: the world specs and routes (spec), the occupancy grid and
footprints (grid), the checks (checks), the four worlds (definitions), the writers (emit) and the
preview picture (preview)."""
