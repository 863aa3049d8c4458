"""Reading the per-step CSV of `egads drive --steps-csv FILE` and `egads eval
--steps-csv DIR` (DIR/<net>.csv), for the scripts in tools/."""
import csv
import sys
from collections import defaultdict


def read_steps(path, required):
    """Returns (rows, episodes): every row as a dict, and the rows grouped by
    episode in file order. Exits naming the file when it cannot be read, is
    empty or lacks one of the `required` columns."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"{path}: cannot read ({e.strerror})")
    if not rows:
        sys.exit(f"{path}: expected the CSV of egads drive/eval --steps-csv, found no rows")
    missing = [k for k in required if k not in rows[0]]
    if missing:
        sys.exit(f"{path}: expected the columns of egads drive/eval --steps-csv, missing {', '.join(missing)}")
    episodes = defaultdict(list)
    for r in rows:
        episodes[r["episode"]].append(r)
    return rows, list(episodes.values())
