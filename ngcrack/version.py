"""The version of ngcrack (one place: the facade, the CLI, provenance and tables read it here)."""

__version__ = "0.1.0"
