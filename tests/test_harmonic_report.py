"""The Ch. 3 report section builds, its checks pass and its figures are written."""

from __future__ import annotations

from symsusp.core.rig import DEFAULT_RIG
from symsusp.report.sections import ch3_harmonic


def test_section_builds(tmp_path):
    sec = ch3_harmonic.build(tmp_path, DEFAULT_RIG, quiet=True)
    assert {f.thesis for f in sec.figures} >= {"Fig. 2.7", "Fig. 2.8", "Fig. 2.9", "Fig. 3.2",
                                              "Fig. 3.3", "Fig. 3.4", "Fig. 3.5", "Fig. 3.6"}
    for f in sec.figures:
        assert (tmp_path / f.filename).stat().st_size > 1000
    assert all(c.passed for c in sec.checks), [(c.closed_form, c.worst_error) for c in sec.checks]
    assert "Table 3.1" in {t.thesis for t in sec.tables}
    eq24 = next(e for e in sec.errata if e.equation == "24")
    assert eq24.status == "differs"
    table = next(t for t in sec.tables if t.thesis == "Table 3.1")
    assert [r[0] for r in table.rows] == [490, 60, 40, 10]
