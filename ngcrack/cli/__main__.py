"""``python -m ngcrack.cli ...``, the same as the ``ngcrack`` console script."""

import sys

from .main import main

sys.exit(main())
