"""The HTML report: what it warns about beside the kappa table."""

from __future__ import annotations

import json

from coarsedrag import config, report


def _check(path, case, steady, drift):
    path.write_text(json.dumps({"case": case, "steady": steady, "drift": drift, "message": "m"}))
    return path


def _page(tmp_path, checks):
    cfg = config.load("demo")
    out = report.write_html(
        tmp_path / "report.html", cfg, figures=[], analysis=[], summary=tmp_path / "none.json",
        runs=[], checks=checks,
    )  # fmt: skip
    return out.read_text()


def test_the_report_warns_above_kappa_of_a_case_still_drifting(tmp_path):
    steady = _check(tmp_path / "a.json", "d50_phi0.050", True, 0.012)
    drifting = _check(tmp_path / "b.json", "d50_phi0.100", False, 0.191)
    page = _page(tmp_path, [steady, drifting])
    kappa_at = page.index("<h2>kappa of 1 - kappa h(phi)</h2>")
    warn_at = page.index("<b>Warning:</b> the slip of d50_phi0.100 (19.1 %) still drifts")
    assert kappa_at < warn_at < page.index("<h2>Figures</h2>")
    assert "d50_phi0.050 (" not in page  # a steady case is not named
    # every case steady: no warning
    assert "<b>Warning:</b> the slip of" not in _page(tmp_path, [steady])
