"""Files: result files, the sweep store, provenance, the shipped tables."""
