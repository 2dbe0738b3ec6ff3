"""``python -m sb3_hindsight``: the ``sb3-hindsight`` command line (train, sweep, report)."""

import sys

from sb3_hindsight.experiments.cli import main

if __name__ == "__main__":
    sys.exit(main())
