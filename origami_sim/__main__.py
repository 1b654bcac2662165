"""``python -m origami_sim`` runs the ``origami-sim`` command."""

import sys

from origami_sim.app.cli import main

sys.exit(main())
