"""What the plot scripts of plots/ share: matplotlib (or exit status 3, which rct reports as a
warning), fixed PNG metadata, and the error handling of their entry points."""

import sys

# Fixed metadata so that the same data gives the same bytes.
PNG_META = {"Software": None}


def pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found for " + sys.executable +
              " (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        sys.exit(3)
    return plt


def run(main, script):
    """Exits with main's status; a bad input file is one line on stderr and status 1."""
    try:
        sys.exit(main(sys.argv))
    except (OSError, ValueError, KeyError, IndexError) as e:
        print(script + ": " + str(e), file=sys.stderr)
        sys.exit(1)
