"""Result JSONs -> results/<profile>/table.csv (paper_results.csv's schema, plus the
per-seed rates) and table.md (ours beside the paper's), ablation.md and guidance.md."""
import csv
import json
import pathlib
import sys

res, dest = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
dest.mkdir(parents=True, exist_ok=True)
paper = {}
with open("data/paper_results.csv") as f:
    rows = [l for l in f if not l.startswith("#")]
for r in csv.DictReader(rows):
    paper[(r["policy"], r["setting"], r["team"])] = (float(r["mean"]), float(r["std"]))

def load(path):
    j = json.load(open(path))
    return 100 * j["success_mean"], 100 * j["success_std"], [100 * s["success_rate"] for s in j["seeds"]], j

ours, missing = [], []
for (policy, setting, team), (pm, ps) in paper.items():
    p = res / f"{policy}_{setting}_{team}.json"
    if p.exists():
        m, s, seeds, _ = load(p)
        ours.append((policy, setting, team, m, s, seeds, pm, ps))
    elif any(setting == o[1] for o in ours) or (res / f"heuristic_{setting}_single.json").exists():
        missing.append((policy, setting, team, pm, ps))
with open(dest / "table.csv", "w") as f:
    f.write("policy,setting,team,mean,std,seeds,paper_mean,paper_std\n")
    for policy, setting, team, m, s, seeds, pm, ps in ours:
        f.write(f"{policy},{setting},{team},{m:.1f},{s:.1f},{' '.join(f'{x:.1f}' for x in seeds)},{pm},{ps}\n")
with open(dest / "table.md", "w") as f:
    f.write("| policy | setting | team | hns (%) | paper (%) |\n|---|---|---|---|---|\n")
    for policy, setting, team, m, s, seeds, pm, ps in ours:
        f.write(f"| {policy} | {setting} | {team} | {m:.1f} ± {s:.1f} | {pm} ± {ps} |\n")
    for policy, setting, team, pm, ps in missing:
        f.write(f"| {policy} | {setting} | {team} | not run | {pm} ± {ps} |\n")

lines = ["| team (1+1) | setting | with teammates (%) | without (%) |", "|---|---|---|---|"]
for s in ["2v1", "2v2"]:
    for x in ["pe-t", "il-long"]:
        a, b = res / f"ablation_heuristic+{x}_{s}_teammates.json", res / f"ablation_heuristic+{x}_{s}_no_teammates.json"
        if a.exists() and b.exists():
            (ma, sa, *_), (mb, sb, *_) = load(a), load(b)
            lines.append(f"| heuristic + {x} | {s} | {ma:.1f} ± {sa:.1f} | {mb:.1f} ± {sb:.1f} |")
(dest / "ablation.md").write_text("\n".join(lines) + "\n")

# The guidance curve (scripts/guidance_curve wrote guidance.csv beside the tables).
curve = dest / "guidance.csv"
if curve.exists():
    rows = list(csv.DictReader(open(curve)))
    lines = ["| operator | minutes | heuristic + PE-T, 2v1 (%) | heuristic + PE-T, 2v2 (%) | IL-Long + PE-T 2+1, 3v3 (%) |",
             "|---|---|---|---|---|"]
    for op, m in sorted({(r["operator"], float(r["minutes"])) for r in rows}):
        cell = {r["setting"]: f"{r['mean']} ± {r['std']}" for r in rows if r["operator"] == op and float(r["minutes"]) == m}
        lines.append(f"| {op} | {m:g} | " + " | ".join(cell.get(s, "-") for s in ["2v1", "2v2", "3v3"]) + " |")
    (dest / "guidance.md").write_text("\n".join(lines) + "\n")
print((dest / "table.md").read_text())
