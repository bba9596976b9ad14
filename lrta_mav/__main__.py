"""``python -m lrta_mav`` runs the command-line interface."""

import sys

from lrta_mav.cli import main

sys.exit(main())
