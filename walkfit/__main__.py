"""``python -m walkfit``: the command-line interface."""
import sys

from walkfit.cli import main

if __name__ == "__main__":
    sys.exit(main())
