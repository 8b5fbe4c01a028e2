"""Many solves: sweeps, toughness from a test, physical units."""
