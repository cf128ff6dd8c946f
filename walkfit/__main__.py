"""``python -m walkfit``: the command line, the same as the installed ``walkfit`` script."""
import sys

from walkfit.cli import main

if __name__ == "__main__":
    sys.exit(main())
