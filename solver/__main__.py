"""``python -m solver``: the command line (:mod:`solver.cli`)."""

import sys

from .cli import main

sys.exit(main())
