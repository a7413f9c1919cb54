"""The README's benchmark table shows what bench/results.json holds."""

import json

from bench import table


def test_readme_table_matches_results():
    results = json.loads(table.RESULTS.read_text())
    text = table.README.read_text()
    inside = text.split(table.START, 1)[1].split(table.END, 1)[0].strip()
    assert inside == table.render(results)


def test_render_marks_targets():
    out = table.render({"x": {"ratio": 2.0, "ns_per_point": 3.0, "baseline": "quad; more",
                              "ratio_to_streaming_pass": 31.0,
                              "target_ratio_to_streaming_pass": 30.0},
                        "y": {"ratio": 2e5, "target": 1e5, "ns_per_point": 1.0,
                              "baseline": "b"}})
    assert "| `x` | 3 | 2 | 31 (≤ 30) ✗ | quad |" in out
    assert "| `y` | 1 | 2e5 (≥ 1e5) ✓ | – | b |" in out


def test_render_shows_both_back_ends_and_the_step_target():
    out = table.render({"z": {"ratio": 2.1, "ns_per_point": 720.0,
                              "ns_per_point_numpy": 1540.0, "target_ns_per_point": 200.0,
                              "baseline": "the NumPy back end (same run)"}})
    assert "| `z` | 720 (NumPy 1.54e3) (≤ 200) ✗ | 2.1 | – | the NumPy back end |" in out

