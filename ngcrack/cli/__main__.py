"""``python -m ngcrack.cli ...``, the same as the ``ngcrack`` console script."""

from .main import console

console()
