"""``reproduce`` and Table 3 by hand: the slider-crank's B2 columns, what each run is asked
for, and the table's text for results written here.

Expected values come from the docs, written out literally: the B2 columns and the
convex run's balanced mode from docs/slider_crank.md ("the run folders
case{1,2,3}-{fa,cs,hcsfa} and case3-convex (balanced)"), the 11 responses of B2 in
their order from ../shared/design.md §7, the archive cap's default 2000 from
docs/study.md, the transmission-angle interval [d, 180 - d] from docs/conventions.md.
The run driver is replaced by a recorder (these tests are about what ``reproduce``
asks for and writes, not about the optimisers).
"""

import csv

import pytest

import fourbar.experiments.reproduce as reproduce_module
from fourbar import registry
from fourbar.experiments.reproduce import buildable_cell, reproduce, reproduce_runs, table3
from tests.test_cases_and_table3 import _fake_result  # a four-bar result dict with the fields table3 reads

# docs/slider_crank.md: cases 1-3 x FA, CS, H-CS-FA on the bounds "b2", then case 3 by convex
B2_RUNS = [
    ("case1-fa", 1, "fa", "b2"),
    ("case1-cs", 1, "cs", "b2"),
    ("case1-hcsfa", 1, "hcsfa", "b2"),
    ("case2-fa", 2, "fa", "b2"),
    ("case2-cs", 2, "cs", "b2"),
    ("case2-hcsfa", 2, "hcsfa", "b2"),
    ("case3-fa", 3, "fa", "b2"),
    ("case3-cs", 3, "cs", "b2"),
    ("case3-hcsfa", 3, "hcsfa", "b2"),
    ("case3-convex", 3, "convex", "b2"),
]
# ../shared/design.md §7: the slider-crank's 11 responses, in order
B2_RESPONSES = ("X_O1", "Y_O1", "X_A", "Y_A", "X_B", "Y_B", "N", "M1", "F_shx", "F_shy", "M_sh")
B2_CASES = {1: B2_RESPONSES[:7], 2: B2_RESPONSES[:8], 3: ("F_shx", "F_shy", "M_sh")}


def test_slider_crank_reproduce_runs_are_b2s_columns():
    assert reproduce_runs("slider-crank") == B2_RUNS

    assert reproduce_runs(registry.get("slider-crank")) == B2_RUNS  # a model as well as its name


def _slider_result(case, alg, reductions, **extra):
    return {
        "case": case,
        "algorithm": alg,
        "bounds": "b2",
        "linkage": "slider-crank",
        "objective_names": list(B2_CASES[case]),
        "reduction_percent": dict(zip(B2_RESPONSES, reductions)),
        "certificate": None,
        "evaluations": 100,
        "wall_time_s": 9.0,
    } | extra


def _record_runs(monkeypatch):
    """Replace the run driver by a recorder; returns the lists of run calls and of existing_run calls."""
    calls, looked_up = [], []

    def fake_run(mech, case, alg, seed, **kw):
        calls.append((mech, case, alg, kw))
        return (
            _slider_result(case, alg, [10.0] * 11, balanced=kw["balanced"])
            if mech.linkage == "slider-crank"
            else _fake_result(case, alg, mech.bounds_name, [10.0] * 12, None, 100)
            | {"min_transmission_angle": mech.min_transmission_angle}
        )

    def fake_existing(out, want, cap, force):
        looked_up.append((out.name, want, cap))
        return None  # nothing there yet: every run is run

    monkeypatch.setattr(reproduce_module, "run_optimization", fake_run)
    monkeypatch.setattr(reproduce_module, "existing_run", fake_existing)
    return calls, looked_up


def test_slider_crank_reproduce_runs_b2_and_only_the_convex_column_balanced(tmp_path, monkeypatch):
    calls, looked_up = _record_runs(monkeypatch)
    results = reproduce(tmp_path, seed=3, iterations=2, linkage="slider-crank")
    assert [(out / f).name for f, _ in results for out in [tmp_path]] == [f for f, *_ in B2_RUNS]
    assert [(case, alg) for _, case, alg, _ in calls] == [(c, a) for _, c, a, _ in B2_RUNS]
    assert {(m.linkage, m.bounds_name, m.name) for m, *_ in calls} == {("slider-crank", "b2", "B2")}
    # docs/slider_crank.md: case3-convex is a balanced run, the paper's algorithms are not
    assert [kw["balanced"] for *_, kw in calls] == [False] * 9 + [True]
    assert [want["balanced"] for _, want, _ in looked_up] == [False] * 9 + [True]
    # a finished run is reused only if kept with the default archive cap, 2000 (docs/study.md)
    assert [name for name, *_ in looked_up] == [f for f, *_ in B2_RUNS] and {cap for *_, cap in looked_up} == {2000}
    md, text = table3(results)
    assert (tmp_path / "table3.md").read_text() == md and (tmp_path / "table3.csv").read_text() == text
    assert md.splitlines()[0] == "# Percentage decrease relative to the original design (B2)"
    assert (
        "| quantity | "
        + " | ".join(
            f"Case {c} {a}"
            for c, a in [
                (1, "FA"),
                (1, "CS"),
                (1, "H-CS-FA"),
                (2, "FA"),
                (2, "CS"),
                (2, "H-CS-FA"),
                (3, "FA"),
                (3, "CS"),
                (3, "H-CS-FA"),
                (3, "convex balanced"),
            ]
        )
        + " |"
        in md.splitlines()
    )


def test_reproduce_puts_the_transmission_rule_on_every_four_bar_run(tmp_path, monkeypatch):
    calls, looked_up = _record_runs(monkeypatch)
    reproduce(tmp_path, seed=1, iterations=2, min_transmission_angle=40.0)
    assert len(calls) == 10 and {m.min_transmission_angle for m, *_ in calls} == {40.0}
    assert {m.linkage for m, *_ in calls} == {"four-bar"} and [kw["balanced"] for *_, kw in calls] == [False] * 10
    # docs/conventions.md: the angle is kept within [d, 180 - d]
    assert (
        "Runs by `fourbar reproduce`, with the transmission angle kept within [40, 140] deg. "
        in (tmp_path / "table3.md").read_text()
    )


def test_table3_of_slider_crank_results_by_hand():
    one = _slider_result(3, "convex", [float(k) for k in range(11)], balanced=True, run_time_s=2.5)
    md, text = table3([("case3-convex", one)])
    lines = md.splitlines()
    assert lines[:2] == ["# Percentage decrease relative to the original design (B2)", ""]
    assert lines[3:5] == ["", "| quantity | Case 3 convex balanced |"]
    assert lines[5] == "|---|---|"
    assert [line.split(" | ")[0] for line in lines[6:17]] == [f"| {n}" for n in B2_RESPONSES]
    assert lines[6] == "| X_O1 | 0.000 |" and lines[16] == "| M_sh | **10.000** |"  # case 3 minimises M_sh
    assert "| wall time [s] | 2.50 |" in lines  # the run's own time (run_time_s) when the result has it
    assert "\r" not in text  # plain "\n" lines, as every CSV of the project
    rows = list(csv.reader(text.splitlines()))
    assert rows[0] == ["quantity", "case3-convex"] and [r[0] for r in rows[1:12]] == list(B2_RESPONSES)
    two = _slider_result(1, "fa", [1.0] * 11, balanced=False)  # without run_time_s: wall_time_s
    lines = table3([("case1-fa", two), ("case3-convex", one)])[0].splitlines()
    assert lines[4:6] == ["| quantity | Case 1 FA | Case 3 convex balanced |", "|---|---|---|"]
    assert "| wall time [s] | 9.00 | 2.50 |" in lines


def test_table3_peak_table_of_slider_crank_results_by_hand():
    peaks = {n: {"peak": 2.0 * (j + 1)} for j, n in enumerate(B2_RESPONSES)}
    r = _slider_result(3, "cs", [1.0] * 11, original_measures=peaks, measures={n: {"peak": 1.0} for n in B2_RESPONSES})
    lines = table3([("case3-cs", r)])[0].splitlines()
    k = lines.index("| quantity | unit | original | Case 3 CS |")
    assert lines[k - 4] == "| wall time [s] | 9.00 |"
    assert lines[k - 3] == "" and lines[k - 1] == "" and lines[k - 2].startswith("Peak |f| over the revolution")
    assert lines[k + 1] == "|---|---|---|---|"
    # design.md §7: X_A a force (N) at A, M1 the driving torque (N m); original peaks 2, 4, ... by position
    assert lines[k + 2 :] == [
        f"| {n} | {'N m' if n in ('M1', 'M_sh') else 'N'} | {2.0 * (j + 1):.4g} | 1 |"
        for j, n in enumerate(B2_RESPONSES)
    ]


def test_table3_rule_note_lists_every_rule_and_an_empty_table_is_b1s():
    a = _fake_result(1, "fa", "b1", [1.0] * 12, None, 100) | {"min_transmission_angle": 40.0}
    b = _fake_result(3, "cs", "b1", [1.0] * 12, None, 100) | {"min_transmission_angle": 30.0}
    c = _fake_result(3, "hcsfa", "b1", [1.0] * 12, None, 100)
    caption = table3([("a", a), ("b", b), ("c", c)])[0].splitlines()[2]
    assert caption.startswith(
        "Bold: the quantities the run's case minimises. Runs by `fourbar reproduce`, with the "
        "transmission angle kept within [30, 150] deg, with the transmission angle kept within "
        "[40, 140] deg. Certificate rows:"
    )
    md, text = table3([])
    assert md.splitlines()[:1] == ["# Percentage decrease relative to the original design (B1)"]
    assert "| quantity |  |" in md.splitlines() and text.splitlines()[0] == "quantity"


@pytest.mark.parametrize(
    "b, cell",
    [
        (None, "n/a"),
        ({"buildable": True, "links": {}}, "yes"),
        ({"buildable": False, "links": {"link 1": {"why": ["mass"]}, "link 3": {"why": []}}}, "no (link 1: mass)"),
        (
            {"buildable": False, "ground_length_changed": False, "links": {"link 2": {"why": ["a", "b"]}}},
            "no (link 2: a, b)",
        ),
        ({"buildable": False, "ground_length_changed": True, "links": {}}, "no (L4)"),
    ],
)
def test_buildable_cell_names_only_what_stops_the_build(b, cell):
    assert buildable_cell(b) == cell
