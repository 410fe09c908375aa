"""Screenshots of a ``.rrd`` in Rerun's web viewer at its start, middle and end (headless Chromium).

    python scripts/rerun_shots.py FILE.rrd OUTDIR [--stem NAME]

Saves ``OUTDIR/NAME-0.png`` .. ``NAME-2.png``, each paused at its time, with the same helpers the
browser test uses (``tests/rerun_web_helpers.py``); needs Chromium (``scripts/setup.sh``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from rerun_web_helpers import shots_over_time

from executor.read import read_rrd


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rrd", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--stem", default="rerun")
    args = ap.parse_args()
    end = read_rrd(args.rrd).event_times[-1] / 1e9
    opening, phases = shots_over_time(args.rrd, args.out, args.stem, [0.0, end / 2, end])
    print(f"opened at {opening.time_ns / 1e9:.3f} s, {opening.play_state}")
    for p in phases:
        print(f"{p.name:>10}  {p.path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
