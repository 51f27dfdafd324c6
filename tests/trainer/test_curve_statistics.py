"""The statistics behind the README's learning-curve claims (zarm_envs.trainer.curve_statistics), and the
curve files they read and plot (zarm_envs.trainer.curve_files)."""

import csv

import pytest

from zarm_envs.trainer import curve_files
from zarm_envs.trainer import curve_statistics as curves


def _rows(replay: str, seed: int, success: list[float]) -> list[dict]:
    return [{"env": "E", "algo": "a", "replay": replay, "seed": str(seed), "epoch": str(i + 1),
             "test_success": str(v)} for i, v in enumerate(success)]


def test_seed_convergence_is_the_first_epoch_whose_ma5_stays_at_0_9_else_censored():
    rows = _rows("x", 0, [0.0] * 5 + [1.0] * 10) + _rows("x", 1, [1.0] * 5 + [0.0] * 5 + [0.5] * 2)
    conv = curves.seed_convergence(rows)[("E", "a", "x")]
    assert conv[0] == (10, True)  # MA5 at epoch 9 (epochs 5-9) is 4/5; from epoch 10 on it is 1.0
    assert conv[1] == (12, False)  # reached 0.9 early but fell: censored at its last epoch


def test_permutation_p_value_is_exact_on_a_hand_example():
    # Both treated seeds converge, both baseline seeds never do: the observed split is the most extreme of
    # the C(4, 2) = 6 splits, and the only one that extreme, so p = 1/6.
    stat, p = curves.logrank_permutation([(10, True), (20, True)], [(50, False), (50, False)])
    assert stat > 0
    assert p == pytest.approx(1 / 6)
    # Swapping the groups turns the sign; every split is at least as large as the least extreme one.
    stat_swapped, p_swapped = curves.logrank_permutation([(50, False), (50, False)], [(10, True), (20, True)])
    assert stat_swapped == pytest.approx(-stat)
    assert p_swapped == pytest.approx(1.0)


def test_no_converged_seed_gives_no_evidence():
    _stat, p = curves.logrank_permutation([(50, False)], [(50, False)])
    assert p == 1.0


def test_compare_replays_reports_times_counts_and_p():
    rows = (_rows("pher", 0, [0.0] * 3 + [1.0] * 9) + _rows("pher", 1, [0.0] * 4 + [1.0] * 8)
            + _rows("her", 0, [0.0] * 12) + _rows("her", 1, [0.2] * 12))
    (line,) = curves.compare_replays(rows, "her", "pher")
    assert line["pher epochs to MA5 0.9 stays"] == "s0:8 s1:9"
    assert line["her epochs to MA5 0.9 stays"] == "s0:>12 s1:>12"
    assert line["converged"] == "2/2 vs 0/2"
    assert line["exact one-sided p"] == pytest.approx(1 / 6, abs=1e-3)


def test_stratified_p_permutes_within_strata_only():
    # Two strata, each with its observed split the unique most extreme of 6: pooled p = 1 / (6 * 6).
    best = curves.logrank_splits([(10, True), (20, True)], [(50, False), (50, False)])
    _stat, p = curves.stratified_permutation([best, best])
    assert p == pytest.approx(1 / 36)
    # One stratum alone gives its own p; a stratum without converged seeds adds nothing.
    empty = curves.logrank_splits([(50, False)], [(50, False)])
    assert curves.stratified_permutation([best, empty])[1] == pytest.approx(1 / 6)
    # A stratum that points the other way weakens the pooled evidence.
    worst = curves.logrank_splits([(50, False), (50, False)], [(10, True), (20, True)])
    assert curves.stratified_permutation([best, worst])[1] > 0.3


def test_compare_adds_a_stratified_line_for_several_strata():
    rows = []
    for env in ("A", "B"):
        for r in (_rows("pher", 0, [0.0] * 3 + [1.0] * 9) + _rows("pher", 1, [0.0] * 4 + [1.0] * 8)
                  + _rows("her", 0, [0.0] * 12) + _rows("her", 1, [0.2] * 12)):
            rows.append(r | {"env": env})
    *per_env, pooled = curves.compare_replays(rows, "her", "pher")
    assert [line["env"] for line in per_env] == ["A", "B"]
    assert pooled["converged"] == "4/4 vs 0/4"
    assert float(pooled["exact one-sided p"]) == pytest.approx(1 / 36, rel=1e-2)


def test_compare_names_the_missing_replay_and_the_ones_present():
    rows = _rows("pher-rank [fixed]", 0, [1.0] * 6) + _rows("her", 0, [0.0] * 6)
    with pytest.raises(curves.CurveComparisonError, match=r"'pher-rank'.*'pher-rank \[fixed\]'"):
        curves.compare_replays(rows, "her", "pher-rank")


def test_a_tag_renames_uniform_her_only_when_asked(tmp_path):
    path = tmp_path / "curves.csv"
    rows = _rows("her", 0, [0.1]) + _rows("pher-rank", 0, [0.2])
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    assert [r["replay"] for r in curve_files.tagged_rows(f"v={path}")] == ["her", "pher-rank [v]"]
    assert [r["replay"] for r in curve_files.tagged_rows(f"v={path}", tag_her=True)] == ["her [v]", "pher-rank [v]"]
    assert [r["replay"] for r in curve_files.tagged_rows(str(path), tag_her=True)] == ["her", "pher-rank"]


def test_plot_moves_a_long_legend_below_the_panel(tmp_path):
    import matplotlib.image

    few = _rows("a", 0, [0.1, 0.5]) + _rows("b", 0, [0.2, 0.6])
    many = few + _rows("c", 0, [0.0, 0.9]) + _rows("d", 0, [0.3, 1.0])
    curve_files.plot_curves(few, tmp_path / "few.png")
    curve_files.plot_curves(many, tmp_path / "many.png")
    height_few = matplotlib.image.imread(tmp_path / "few.png").shape[0]
    height_many = matplotlib.image.imread(tmp_path / "many.png").shape[0]
    assert height_few == round(3.6 * 110)
    assert height_many > height_few  # the figure grows by the legend's rows below the panel
