"""Specimen definitions (TOML data), installed as ``ngcrack.specimens``.

Each ``*.toml`` file here describes one specimen: its dimensions in units of h,
its named boundaries and its default tip refinement.  ``ngcrack.fem.mesh`` reads
them; a new specimen is a new file here.
"""
