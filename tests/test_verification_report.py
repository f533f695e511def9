"""examples/verification_report.py --quick: one folder with the figures, comparisons and studies,
and a report whose numbers are the run's."""

import importlib
import json
import re

import pytest

from test_examples import ROOT


@pytest.mark.slow
def test_quick_verification_report(tmp_path, monkeypatch):
    """The quick form (about a minute): every output is written, the report carries the run's numbers
    (no NaN, no placeholder), and Example 1's integrators show order 2 in dt even on the short span."""
    monkeypatch.syspath_prepend(str(ROOT / "examples"))  # importable by name, so its workers can unpickle jobs
    facts = importlib.import_module("verification_report").main(["--quick", "--out", str(tmp_path / "v"), "--docs",
                                              str(tmp_path / "docs" / "verification.md")])
    out = tmp_path / "v"
    for name in ("figures/fig07.png", "figures/fig12.png", "compare/ex1-sliding-2/compare.json",
                 "compare/ex3-sliding-4/compare.png", "study/ex1.png", "study/ex2/beam-integrators/study.csv",
                 "study/ex3/solid-reference.csv", "verification.json"):
        assert (out / name).stat().st_size > 0, name
    text = (tmp_path / "docs" / "verification.md").read_text()
    assert not re.search(r"\bnan\b|\binf\b", text, re.IGNORECASE) and "None" not in text
    assert (tmp_path / "docs" / "img" / "verification" / "study-ex2.png").exists()
    for orders in facts["study"][1]["beam_orders"].values():
        assert all(abs(p - 2.0) < 0.3 for p in orders), orders
    # the figures in the text are those of verification.json
    saved = json.loads((out / "verification.json").read_text())
    for entry in saved["study"]["1"]["cheapest"]["beam"].values():
        assert entry["setting"] is None or f"{entry['error']:.2e}" in text
    gap = saved["compare"]["runs"]["ex1-full-4"]["peak_gap"]
    assert f"{100 * gap:+.2f} %" in text
    assert re.search(r"floor \d\.\de-\d\d m", text)
