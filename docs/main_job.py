"""The main job's figures, measured once and quoted everywhere: check a run against them, or write them.

``docs/figures.json`` holds the figures of the README's main job (the paper's Example 1 on the beam and on
the solid) that the README and the documentation quote: the docs include them from that file
(``docs/conf.py`` makes each a substitution), ``tests/test_docs.py`` checks that the README quotes them, and
CI runs the main job from the installed wheel and checks its runs against them::

    python docs/main_job.py OUT/ex1-beam OUT/ex1-solid            # exit 1 naming each figure that differs
    python docs/main_job.py OUT/ex1-beam OUT/ex1-solid --write    # measure them anew into docs/figures.json

Only the figures a run determines are checked (dofs, steps, peaks, stresses; printed to the digits quoted);
wall times and the solid's iteration count (its refresh rule prices by measured times) are not.
"""

import argparse
import csv
import json
import platform
import sys
from datetime import date
from pathlib import Path

FIGURES = Path(__file__).resolve().parent / "figures.json"


def measured(folder):
    """The checked figures of one run folder (``history.csv`` and ``summary.json``), as the docs print them."""
    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text())
    with open(folder / "history.csv") as file:
        rows = [(float(row["t"]), float(row["tip.v"])) for row in csv.DictReader(file)]
    t_peak, v_peak = max(rows, key=lambda row: abs(row[1]))
    return {"model": summary["model"], "status": summary["status"], "dofs": summary["dofs"],
            "steps": summary["steps"], "peak_v_m": f"{abs(v_peak):.6g}", "peak_t_s": f"{t_peak:.4g}",
            "max_von_mises_MPa": f"{summary['max_von_mises'] / 1e6:.3g}",
            "max_von_mises_t_s": f"{summary['max_von_mises_at']['t']:.2g}"}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("beam", type=Path, help="run folder of the beam path")
    parser.add_argument("solid", type=Path, help="run folder of the solid path")
    parser.add_argument("--write", action="store_true", help="write the figures into docs/figures.json")
    args = parser.parse_args(argv)
    runs = {"beam": measured(args.beam), "solid": measured(args.solid)}
    gap = 1 - float(runs["solid"]["peak_v_m"]) / float(runs["beam"]["peak_v_m"])
    runs["solid"]["below_beam_percent"] = f"{100 * gap:.2f}"
    table = json.loads(FIGURES.read_text())
    if args.write:
        runs["beam"]["wall_s"] = f"{json.loads((args.beam / 'summary.json').read_text())['wall_s']:.2g}"
        runs["solid"]["wall_s"] = f"{json.loads((args.solid / 'summary.json').read_text())['wall_s']:.2g}"
        table["main_job"].update(runs, date=date.today().isoformat(),
                                 machine=f"{platform.machine()}, {platform.python_version()}")
        FIGURES.write_text(json.dumps(table, indent=2) + "\n")
        print(f"wrote {FIGURES}")
        return 0
    differ = [f"{path}.{key}: run {value}, docs {table['main_job'][path].get(key)}"
              for path, figures in runs.items() for key, value in figures.items()
              if table["main_job"][path].get(key) != value]
    for line in differ:
        print(line, file=sys.stderr)
    print("main job: " + ("differs from docs/figures.json" if differ else "the figures of docs/figures.json"))
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
