"""The HTML report: what it warns about beside the kappa table."""

from __future__ import annotations

import json
import math

from coarsedrag import config, report


def _check(path, case, steady, drift):
    path.write_text(json.dumps({"case": case, "steady": steady, "drift": drift, "message": "m"}))
    return path


def _page(tmp_path, checks):
    kappa = tmp_path / "kappa.csv"
    kappa.write_text("group,method,kappa\nd50,eulerian,2.8\n")
    out = report.write_html(
        tmp_path / "report.html", config.load("demo"), figures=[], analysis=[kappa],
        summary=tmp_path / "none.json", runs=[], checks=checks,
    )  # fmt: skip
    return out.read_text()


def test_the_report_warns_above_kappa_of_a_case_still_drifting(tmp_path):
    steady = _check(tmp_path / "a.json", "d50_phi0.050", True, 0.012)
    drifting = _check(tmp_path / "b.json", "d50_phi0.100", False, 0.191)
    short = _check(tmp_path / "c.json", "d50_phi0.200", False, math.nan)  # < 3 snapshots
    page = _page(tmp_path, [steady, drifting, short])
    kappa_at = page.index("<h2>kappa of 1 - kappa h(phi)</h2>")
    warn_at = page.index(
        "<b>Warning:</b> the slip of d50_phi0.100 (19.1 %), d50_phi0.200 (too few snapshots "
        "to tell) is not steady"
    )
    assert kappa_at < warn_at < page.index("<table", kappa_at)  # above the kappa table
    assert "d50_phi0.050 (" not in page  # a steady case is not named
    # every case steady: no warning
    assert "<b>Warning:</b> the slip of" not in _page(tmp_path, [steady])
