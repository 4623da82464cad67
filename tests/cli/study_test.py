"""scripts/study against a stand-in hns that records its calls, in a scratch checkout:
status lists what is missing; run trains each needed run once (reusing stages with --from, the
seed's own folder) and plays each missing row into games/; a rerun does nothing; tables writes
the rows and the paired comparisons (success, and capture time on the games both won) and --check fails once a table is edited;
games with the seekers' collaboration figures add their columns; a study with an
unknown key or a row playing an undeclared run is refused with a line naming it.
    python3 tests/cli/study_test.py SOURCE_DIR
"""
import json
import os
import pathlib
import subprocess
import sys
import tempfile

SRC = pathlib.Path(sys.argv[1]).resolve()
STAND_IN = r'''#!/usr/bin/python3
import json, pathlib, sys
args = sys.argv[1:]
with open("calls", "a") as f:
    f.write(" ".join(args) + "\n")
opt = lambda k, d=None: args[args.index(k) + 1] if k in args else d
out = pathlib.Path(opt("--out"))
if args[0] == "train":
    out.mkdir(parents=True, exist_ok=True)
    (out / "policy.pt").write_text("")
    sets = dict(a.split("=", 1) for a in args if "=" in a and not a.startswith("-"))
    (out / "config.yaml").write_text(f"train:\n  method: {opt('--method')}\n  seed: {sets['train.seed']}\n")
else:
    first, seeds, n = int(opt("--first-seed")), int(opt("--seeds")), int(opt("--episodes"))
    policy = opt("--policy")
    won = lambda s, k: (k + s + (3 if "pe-t" in policy else 0) + len(policy)) % 4 != 0
    capture = 50.0 if "pe-t" in policy else 60.0  # a PE-T team catches 10 s sooner
    games = [dict(seed=s, episode=k, success=won(s, k), last_capture_s=capture if won(s, k) else -1.0)
             for s in range(first, first + seeds) for k in range(n)]
    doc = dict(setting=opt("--setting"), policy="x", team="single" if "--team" not in args else opt("--team"),
               seeds=[dict(seed=s, episodes=n) for s in range(first, first + seeds)],
               success_mean=sum(g["success"] for g in games) / len(games), episodes=games,
               config=f"eval:\n  policy: \"{policy}\"\n  precision: int8\n")
    out.write_text(json.dumps(doc))
'''
STUDY = '''title: a test study
profile: configs/p.yaml
hns: ./hns
data: {heuristic: d/h.h5, human: "d/human_*.h5", make: "true"}
runs_dir: w/runs
train_seeds: [42, 43]
runs:
  il-long: {method: il-long, human: false}
  pe-t: {method: pe-t}
  pe-t-future: {method: pe-t, from: [pe-t], set: [train.human_target=future], folder: "pe-t_future{at}_40min"}
rows:
  - {setting: 3v3, label: heuristic, play: heuristic}
  - {setting: 3v3, label: il-long, play: il-long}
  - {setting: 3v3, label: mix, play: "il-long,pe-t-future", team: 2+1}
  - {setting: 3v3, label: before, play: "pe-t:pe-t-head"}
tables:
  table: {first_seed: 500, seeds: 2, episodes: 10, rows: ["3v3 heuristic", "3v3 il-long", "3v3 mix"]}
  extra: {first_seed: 1000, seeds: 1, episodes: 10, rows: ["3v3 before"]}
  again: {first_seed: 500, seeds: 2, episodes: 10, rows: ["3v3 il-long"]}  # the same games as table's: played once
comparisons:
  - [mix over IL-Long, 3v3, mix, il-long]
'''
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"study_test: FAIL: {what}")


def study(root, *args):
    r = subprocess.run([sys.executable, str(SRC / "scripts/study"), *args, "--root", str(root)], cwd=root,
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


with tempfile.TemporaryDirectory() as tmp:
    root = pathlib.Path(tmp)
    for d in ("configs", "d", "studies"):
        (root / d).mkdir()
    (root / "configs/p.yaml").write_text("eval:\n  precision: int8\n")
    for f in ("d/h.h5", "d/human_2v1.h5", "d/human_3v3.h5"):
        (root / f).write_text("")
    (root / "hns").write_text(STAND_IN)
    os.chmod(root / "hns", 0o755)
    path = root / "studies/t.yaml"
    path.write_text(STUDY)

    # status: three runs a seed for the rows (pe-t because pe-t-future reuses it), five games a seed but one heuristic.
    code, out = study(root, "status", str(path))
    check(code == 0 and out.count("missing  train") == 6, f"status trains: {out}")
    check(out.count("missing  eval") == 7, f"status plays 7 games (a row two tables play alike once): {out}")

    code, out = study(root, "run", str(path))
    calls = (root / "calls").read_text().splitlines()
    trains = [c for c in calls if c.startswith("train")]
    check(code == 0 and len(trains) == 6, f"run trains 6 runs: {out} {calls}")
    future43 = [c for c in trains if "--out w/runs/pe-t_future@43_40min " in c]
    check(future43 and "--from w/runs/pe-t@43" in future43[0] and "train.human_target=future" in future43[0]
          and "--human d/human_2v1.h5,d/human_3v3.h5" in future43[0], f"pe-t-future@43 reuses pe-t@43: {future43}")
    check(all("--human" not in c for c in trains if "--method il-long" in c), "il-long gets no D_human")
    mix = [c for c in calls if c.startswith("eval") and "--team 2+1" in c and "@43" in c]
    check(mix and "--policy il-long=w/runs/il-long@43,pe-t-future=w/runs/pe-t_future@43_40min" in mix[0], f"mix: {mix}")
    before = [c for c in calls if "w/runs/pe-t/stages/pe-t-head/best.pt" in c]
    check(before and "--first-seed 1000 --seeds 1" in before[0], f"the stage row plays its checkpoint: {before}")
    check(sum(c.startswith("eval") and "--policy heuristic" in c for c in calls) == 1, "the heuristic row plays once")

    # A rerun finds everything done by reading the runs' configs and the games, whatever their names.
    for g in (root / "results/t/games").glob("*.json"):
        g.rename(g.with_name("renamed_" + g.name))
    code, out = study(root, "run", str(path))
    check(code == 0 and "nothing missing" in out and len((root / "calls").read_text().splitlines()) == len(calls),
          f"a rerun does nothing: {out}")
    # Games are matched on the run folders' names: the same games, run folders elsewhere (another machine's).
    path.write_text(STUDY.replace("runs_dir: w/runs", "runs_dir: elsewhere/runs"))
    code, out = study(root, "status", str(path))
    check(code == 0 and "0 steps missing" in out, f"games match the runs by name: {out}")
    path.write_text(STUDY)

    code, out = study(root, "tables", str(path))
    table = (root / "results/t/table.csv").read_text().splitlines()
    check(code == 0 and table[0] == "setting,policy,team,train_seeds,mean,spread,per_seed", f"table: {out}")
    check(table[1].startswith("3v3,heuristic,3,42 43,") and table[3].startswith("3v3,mix,2+1,42 43,"), f"rows: {table}")
    comparisons = (root / "results/t/comparisons.csv").read_text().splitlines()
    check(len(comparisons) == 2 and comparisons[1].startswith("mix over IL-Long,3v3,42 43,") and ",40," in comparisons[1],
          f"the comparison pairs 2 x 2 x 10 games: {comparisons}")
    check(comparisons[0].endswith(",capture_diff_s,capture_ci95_s,capture_pairs,capture_claim,capture_per_seed")
          and ",-10.0,0.0," in comparisons[1], f"the capture time is paired on the games both won: {comparisons}")
    # Capture time by success's rule: both seeds 10 s sooner is a claim, and each seed's sign is kept.
    check(comparisons[1].endswith(",26,yes,-10.0 -10.0"), f"the capture time's claim and seeds: {comparisons}")
    check(study(root, "tables", "--check", str(path))[0] == 0, "--check passes on what tables wrote")
    (root / "results/t/table.csv").write_text("edited\n")
    code, out = study(root, "tables", "--check", str(path))
    check(code == 1 and "results/t/table.csv differs" in out, f"--check fails on an edited table: {out}")

    # Games with the seekers' collaboration figures add their columns, pooled over the row's
    # episodes (nulls left out); rows whose games lack them are blank, and a table none of whose
    # games has them keeps its columns.
    extra = (root / "results/t/extra.csv").read_text()
    for g in (root / "results/t/games").glob("*.json"):
        doc = json.loads(g.read_text())
        if '"heuristic"' in doc["config"]:
            for e in doc["episodes"]:
                e.update(spread_m=10.0 + 2 * (e["episode"] % 2), close_in_deg=90.0 if e["episode"] < 2 else None)
            g.write_text(json.dumps(doc))
    code, out = study(root, "tables", str(path))
    table = (root / "results/t/table.csv").read_text().splitlines()
    check(code == 0 and table[0] == "setting,policy,team,train_seeds,mean,spread,per_seed,spread_m,close_in_deg",
          f"collaboration columns: {out} {table}")
    check(table[1].endswith(",11.0,90.0") and table[2].endswith(",,"), f"pooled figures, blank without: {table}")
    check((root / "results/t/extra.csv").read_text() == extra, "a table without the figures is unchanged")

    # Bad study files: one line naming the file and what is wrong.
    path.write_text(STUDY + "colour: red\n")
    code, out = study(root, "status", str(path))
    check(code != 0 and "unknown key colour" in out and "t.yaml" in out, f"unknown key: {out}")
    path.write_text(STUDY.replace('play: "pe-t:pe-t-head"', "play: pe-x"))
    code, out = study(root, "status", str(path))
    check(code != 0 and "plays 'pe-x'" in out, f"undeclared run: {out}")

sys.exit(1 if failures else 0)
