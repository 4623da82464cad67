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

# The guidance curve (scripts/guidance_curve wrote guidance.csv beside the tables): each
# cell the success and, where it was paired, the difference against 0 minutes.
curve = dest / "guidance.csv"
if curve.exists():
    rows = list(csv.DictReader(open(curve)))
    lines = ["| operator | fine-tuning | training seed | minutes | heuristic + PE-T, 2v1 (%) "
             "| heuristic + PE-T, 2v2 (%) "
             "| IL-Long + PE-T 2+1, 3v3 (%) | held-out agreement (%) |", "|---|---|---|---|---|---|---|---|"]

    def key(r):
        return r["operator"], r.get("finetune") or "future", r.get("train_seed") or "42", float(r["minutes"])

    def cell(r):
        has_pair = r.get("diff_vs_0") and float(r["minutes"])
        paired = f" ({float(r['diff_vs_0']):+.1f} ± {r['ci95_vs_0']})" if has_pair else ""
        return f"{r['mean']} ± {r['std']}{paired}"

    for k in sorted({key(r) for r in rows}):
        cells = {r["setting"]: cell(r) for r in rows if key(r) == k}
        agree = next((r.get("agreement") for r in rows if key(r) == k and r.get("agreement")), "-")
        by_setting = " | ".join(cells.get(s, "-") for s in ["2v1", "2v2", "3v3"])
        lines.append(f"| {k[0]} | {k[1]} | {k[2]} | {k[3]:g} | {by_setting} | {agree} |")
    (dest / "guidance.md").write_text("\n".join(lines) + "\n")
print((dest / "table.md").read_text())
