"""Data shipped with ngcrack: the Lambda(Pe, nu) tables and the cohesive-zone tables of ngcrack.io.tables."""
