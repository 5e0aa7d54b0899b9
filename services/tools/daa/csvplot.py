"""Shared start of the dsaa-daa plot scripts: the command line, the CSV rows, matplotlib on
the Agg backend."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)

FT = 0.3048


def load(doc):
    """(rows, out_png, title) from `script IN.csv OUT.png [TITLE]`; exits with `doc` on bad usage
    and names the file when it holds no rows."""
    if len(sys.argv) < 3:
        sys.exit(doc)
    with open(sys.argv[1]) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("no rows in " + sys.argv[1])
    return rows, sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else sys.argv[1]
