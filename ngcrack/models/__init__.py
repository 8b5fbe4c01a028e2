"""Specimen models: the long strip (Section 3, :mod:`~ngcrack.models.strip`), the crack-tip model
(Appendix B, :mod:`~ngcrack.models.tip`) and the 3D sheet (:mod:`~ngcrack.models.sheet`), and the
table that names each model's parts (:mod:`~ngcrack.models.registry`)."""
