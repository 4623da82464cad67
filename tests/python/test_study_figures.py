"""scripts/study_figures.py on a tiny hand-made study: the figures appear beside their CSVs, the
same CSV draws the same bytes, --check passes until a CSV changes and then names the stale figure,
a guidance table becomes curves (or bars where its rows make none), a run's metrics.csv a panel a
stage.

Run by ctest (study_figures) with Debian's python3-pytest, -matplotlib and -yaml; no hns needed.
"""
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts/study_figures.py"
sys.path.insert(0, str(SCRIPT.parent))
import study_figures  # noqa: E402  (scripts/ is no package)

# A study with a headline table (the paper's figure on two rows) and a guidance table.
STUDY = """
title: A tiny study
profile: [configs/profiles/cpu.yaml]
train_seeds: [42, 43]
runs:
  pe-t: {method: pe-t}
  pe-t-10min: {method: pe-t, from: [pe-t], set: [train.guidance_minutes=10]}
readme:
  table: table
  rows:
    - [3v3, heuristic, heuristic, 36.4 ± 4.1]
    - [3v3, pe-t, PE-T, 86.0 ± 4.3]
rows:
  - {setting: 3v3, label: heuristic, play: heuristic}
  - {setting: 3v3, label: pe-t, play: pe-t}
  - {setting: 3v3, label: pe-t before fine-tuning, play: "pe-t:pe-t-head"}
  - {setting: 3v3, label: pe-t (10 min), play: pe-t-10min}
tables:
  table: {first_seed: 1000, seeds: 1, episodes: 10, rows: ["3v3 heuristic", "3v3 pe-t"]}
  guidance: {first_seed: 1000, seeds: 1, episodes: 10, rows: ["3v3 heuristic", "3v3 pe-t before fine-tuning", "3v3 pe-t (10 min)", "3v3 pe-t"]}
comparisons:
  - [pe-t over heuristic, 3v3, pe-t, heuristic]
  - [10 min over before, 3v3, pe-t (10 min), pe-t before fine-tuning]
  - [40 min over before, 3v3, pe-t, pe-t before fine-tuning]
"""
HEADER = "setting,policy,team,train_seeds,mean,spread,per_seed\r\n"
TABLE = HEADER + "3v3,heuristic,3,42,35.3,,35.3\r\n3v3,pe-t,3,42 43,59.8,1.2,61.1 58.5\r\n"
GUIDANCE = HEADER + ("3v3,heuristic,3,42,35.3,,35.3\r\n3v3,pe-t before fine-tuning,3,42 43,58.4,4.0,54.2 62.6\r\n"
                     "3v3,pe-t (10 min),3,42 43,58.7,2.2,57.6 59.8\r\n3v3,pe-t,3,42 43,59.8,1.2,61.1 58.5\r\n")
COMPARISONS_HEADER = ("comparison,setting,train_seeds,diff,ci95,pairs,resolved,sign_agrees,claim,per_seed,"
                      "capture_diff_s,capture_ci95_s,capture_pairs\r\n")
COMPARISONS = COMPARISONS_HEADER + "pe-t over heuristic,3v3,42,24.5,3.7,20,yes,yes,no,+24.5,1.0,2.0,10\r\n"
GUIDANCE_COMPARISONS = COMPARISONS_HEADER + ("10 min over before,3v3,42 43,0.3,3.7,40,no,no,no,+3.3 -2.7,0.1,3.5,20\r\n"
                                             "40 min over before,3v3,42 43,1.4,3.7,40,no,no,no,+6.9 -3.6,1.3,3.4,20\r\n")


def write(path, text):
    path.write_text(text, newline="")


@pytest.fixture()
def study(tmp_path):
    """The study file and its results folder with hand-made CSVs."""
    write(tmp_path / "tiny.yaml", STUDY)
    results = tmp_path / "results"
    results.mkdir()
    for name, text in [("table.csv", TABLE), ("comparisons.csv", COMPARISONS), ("guidance.csv", GUIDANCE),
                       ("guidance_comparisons.csv", GUIDANCE_COMPARISONS)]:
        write(results / name, text)
    return tmp_path / "tiny.yaml", results


def cli(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def test_draws_every_figure_beside_its_csv_and_check_passes(study):
    path, results = study
    drawn = study_figures.draw_study(path, results)
    names = sorted(p.name for p in drawn)
    assert names == ["comparisons.png", "guidance.png", "guidance_comparisons.png", "table.png"]
    for p in drawn:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (results / "figures.json").exists()
    assert study_figures.check_study(path, results) == []
    assert cli("--check", path, "--results", results).returncode == 0


def test_the_same_csv_draws_the_same_bytes(study):
    path, results = study
    first = {p.name: p.read_bytes() for p in study_figures.draw_study(path, results)}
    again = {p.name: p.read_bytes() for p in study_figures.draw_study(path, results, force=True)}
    assert first == again


def test_check_names_the_figure_whose_csv_changed(study):
    path, results = study
    study_figures.draw_study(path, results)
    write(results / "table.csv", TABLE.replace("59.8,1.2", "60.1,1.2"))
    problems = study_figures.check_study(path, results)
    assert len(problems) == 1 and "table.png" in problems[0] and "stale" in problems[0]
    run = cli("--check", path, "--results", results)
    assert run.returncode == 1 and run.stdout.count("\n") == 1 and "table.png" in run.stdout
    # Drawn again, it is current; a study part the figure reads (the paper's figure) counts too.
    study_figures.draw_study(path, results)
    assert study_figures.check_study(path, results) == []
    write(path, STUDY.replace("86.0 ± 4.3", "85.0 ± 4.3"))
    assert [p for p in study_figures.check_study(path, results) if "table.png" in p]


def test_a_missing_figure_is_reported(study):
    path, results = study
    study_figures.draw_study(path, results)
    (results / "guidance.png").unlink()
    problems = study_figures.check_study(path, results)
    assert len(problems) == 1 and "guidance.png: missing" in problems[0]


def test_guidance_rows_make_one_curve_over_minutes(study):
    path, results = study
    inputs = study_figures.study_figures(study_figures.load_study(path), results)["guidance.png"]
    found = study_figures.guidance_curves(inputs)
    assert [c["name"] for c in found["curves"]] == ["3v3 pe-t"]
    points = found["curves"][0]["points"]
    # The label without minutes is the profile's 40 (configs/profiles/cpu.yaml); the heuristic a reference.
    assert [p["minutes"] for p in points] == [0.0, 10.0, 40.0]
    assert points[0]["gain"] is None and points[2]["gain"]["ci"] == 3.7
    assert [r["name"] for r in found["references"]] == ["3v3 heuristic"]


def test_a_guidance_table_that_makes_no_curve_is_bars(study):
    path, results = study
    # 40 minutes twice: the label's, and the profile's of the label without minutes.
    write(results / "guidance.csv", GUIDANCE + "3v3,pe-t (40 min),3,42,50.0,,50.0\r\n")
    inputs = study_figures.study_figures(study_figures.load_study(path), results)["guidance.png"]
    assert study_figures.guidance_curves(inputs) is None
    assert study_figures.draw_study(path, results)[0].exists()


def test_paper_figures_parse():
    assert study_figures.paper_figure("86.0 ± 4.3") == (86.0, 4.3)
    assert study_figures.paper_figure("11/20") == (55.0, None)
    assert study_figures.paper_figure("") is None


def test_run_training_curves(tmp_path):
    write(tmp_path / "metrics.csv", "stage,epoch,train_loss,val_loss,samples_per_s\n"
          "team,0,9.1,7.2,180\nteam,1,6.4,5.9,240\npe-t-head,0,3.9,3.7,400\npe-t-head,1,3.5,inf,401\n")
    run = cli("--run", tmp_path, "--out", tmp_path / "curves.png")
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "curves.png").read_bytes()[:4] == b"\x89PNG"
    assert study_figures.stage_epochs((tmp_path / "metrics.csv").read_text()).keys() == {"team", "pe-t-head"}
    assert cli("--run", tmp_path / "nothing").returncode == 1
