"""The cpu profile's rows and named comparisons over training seeds, on the evaluation seeds:

    /usr/bin/python3 scripts/seed_study.py [--curve work/curve] [--scale work/scale] [--out results/cpu]
                                           [--seeds "42 43 44"]
    /usr/bin/python3 scripts/seed_study.py --study work/cpu --out results/cpu --prefix seeds48 [--tag _3x50]

The second form reads the rows scripts/seed_runs evaluated (DIR/results/seeds); --tag picks the
rows it ran at fewer episodes (`scripts/seed_runs --episodes 50` names them <stem><@S>_3x50.json).

Reads the evaluations that scripts/guidance_curve (CURVE/results: the IL-Long + PE-T 2+1 team
before and after fine-tuning), the learning curve (SCALE/eval_final: IL-Long on 3v3) and the
single-policy evaluations in CURVE/alone (`hns eval --episodes 150` of PE-T, IL-Long on 2v1 and
the heuristic) made for each training seed (42 is the plain name, others @S), and writes
OUT/seeds_table.csv (each row's mean over the training seeds, their spread and every seed's
rate) and OUT/seeds_comparisons.csv (each named comparison's pooled paired difference over the
seeds' games, and whether every seed's own difference has its sign; `claim` needs both, and at
least two training seeds: one seed's resolved difference is one draw, not a claim).
"""
import argparse
import csv
import json
import os
import pathlib
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hns_stats  # noqa: E402


def at(seed):
    return "" if seed == "42" else f"@{seed}"


# The named rows: (setting, policy, team) and the stem scripts/seed_runs names its JSON by.
STUDY_ROWS = [
    ("3v3", "heuristic", "3", "3v3_heuristic"),
    ("3v3", "il-long", "3", "3v3_il-long"),
    ("3v3", "pe-t", "3", "3v3_pe-t"),
    ("3v3", "il-long+pe-t (1+2)", "1+2", "3v3_il-long+pe-t_1+2"),
    ("2v1", "heuristic", "2", "2v1_heuristic"),
    ("2v1", "il-long", "2", "2v1_il-long"),
    ("2v1", "pe-t", "2", "2v1_pe-t"),
]
# The guided teams: one PE-T beside IL-Long or the heuristic, before fine-tuning, on the profile's
# label (the clicks) and on the paper's (runs/pe-t-future).
GUIDED_TEAMS = (("3v3", "il-long", "2+1"), ("2v1", "il-long", "1+1"), ("2v1", "heuristic", "1+1"),
                ("2v2", "heuristic", "1+1"))
STUDY_ROWS += [(setting, f"{partner}+pe-t{policy}", team, f"{setting}_{partner}+{stem}")
               for setting, partner, team in GUIDED_TEAMS
               for policy, stem in ((" (before fine-tuning)", f"pe-t_{team}_before"), ("", f"pe-t_{team}"),
                                    (" (future)", f"pe-t-future_{team}"))]
# The pipeline's other methods, alone on the two settings the cpu profile plays.
STUDY_ROWS += [(setting, method, setting[0], f"{setting}_{method}")
               for setting in ("3v3", "2v1") for method in ("il", "il-ft", "il-long-ft", "pe-n", "pe-h")]
# IL-FT, IL-Long-FT, PE-N and PE-H fine-tuned on the paper's label (train.human_target=future)
# where the profile learns the clicks.
STUDY_ROWS += [(setting, f"{method} (future)", setting[0], f"{setting}_{method}-future")
               for setting in ("3v3", "2v1") for method in ("il-ft", "il-long-ft", "pe-n", "pe-h")]
# PE-T alone before its fine-tuning (its pe-t-head stage) and fine-tuned on the paper's label.
STUDY_ROWS += [(setting, policy, setting[0], f"{setting}_{stem}") for setting in ("3v3", "2v1")
               for policy, stem in (("pe-t (before fine-tuning)", "pe-t_before"), ("pe-t (future)", "pe-t-future"))]
# The paper's mixes of IL-Long with another method: 2+1 and 1+2 on 3v3, 1+1 on 2v1.
MIX_TEAMS = (("3v3", "2+1"), ("3v3", "1+2"), ("2v1", "1+1"))


def mix_row(partner, team):
    """A mix's policy name in the table: the 1+2 team is named apart from the 2+1 one."""
    return f"il-long+{partner}" + (" (1+2)" if team == "1+2" else "")


STUDY_ROWS += [(setting, mix_row(m, team), team, f"{setting}_il-long+{m}_{team}")
               for m in ("il-long-ft", "pe-n", "pe-h") for setting, team in MIX_TEAMS]
# IL-Long-FT on the paper's label beside IL-Long: is the mix's lead the clicks or the mix?
STUDY_ROWS += [("3v3", "il-long+il-long-ft (future)", "2+1", "3v3_il-long+il-long-ft-future_2+1")]


def rows_of_study(study, tag=""):
    """The rows from scripts/seed_runs: STUDY/results/seeds/<stem><@S><tag>.json (the heuristic's once)."""
    seeds = study / "results/seeds"
    def path_of(stem):
        once = stem.endswith("_heuristic")
        return lambda s: seeds / f"{stem}{'' if once else at(s)}{tag}.json"
    return {(setting, policy, team): path_of(stem) for setting, policy, team, stem in STUDY_ROWS}


def rows_of(curve, scale):
    """(setting, policy, team) -> a function from training seed to its eval JSON."""
    return {
        ("3v3", "heuristic", "3"): lambda s: curve / "alone/3v3_heuristic.json",
        ("3v3", "il-long", "3"): lambda s: scale / f"eval_final/3v3_base{at(s)}.json",
        ("3v3", "pe-t", "3"): lambda s: curve / f"alone/3v3_pe-t{at(s)}.json",
        ("3v3", "il-long+pe-t (before fine-tuning)", "2+1"):
            lambda s: curve / f"results/guidance_planner_waypoint{at(s)}_0min_3v3.json",
        ("3v3", "il-long+pe-t", "2+1"): lambda s: curve / f"results/guidance_planner_waypoint{at(s)}_40min_3v3.json",
        ("3v3", "il-long+pe-t (1+2)", "1+2"): lambda s: curve / f"alone/3v3_il-long+pe-t_1+2{at(s)}.json",
        ("2v1", "heuristic", "2"): lambda s: curve / "alone/2v1_heuristic.json",
        ("2v1", "il-long", "2"): lambda s: curve / f"alone/2v1_il-long{at(s)}.json",
        ("2v1", "pe-t", "2"): lambda s: curve / f"alone/2v1_pe-t{at(s)}.json",
        ("2v1", "il-long+pe-t", "1+1"): lambda s: curve / f"alone/2v1_il-long+pe-t{at(s)}.json",
    }


COMPARISONS = [  # name, setting, A row, B row
    ("IL-Long over the heuristic", "3v3", "il-long", "heuristic"),
    ("PE-T over IL-Long", "3v3", "pe-t", "il-long"),
    ("IL-Long + PE-T 1+2 over IL-Long", "3v3", "il-long+pe-t (1+2)", "il-long"),
    ("IL-Long over the heuristic", "2v1", "il-long", "heuristic"),
    ("PE-T over IL-Long", "2v1", "pe-t", "il-long"),
]


def guided_comparisons(setting, partner, team):
    """A guided team's comparisons: fine-tuning against before, the paper's label against both, and,
    beside IL-Long, each of the three against IL-Long alone."""
    guided = f"{partner}+pe-t"
    before, future = f"{guided} (before fine-tuning)", f"{guided} (future)"
    pairs = [("after fine-tuning over before", guided, before),
             ("on the paper's label over before fine-tuning", future, before),
             ("on the paper's label over on the clicks", future, guided)]
    if partner == "il-long":
        pairs = [("over IL-Long", guided, "il-long"), ("before fine-tuning over IL-Long", before, "il-long"),
                 ("on the paper's label over IL-Long", future, "il-long")] + pairs
    label = {"il-long": "IL-Long", "heuristic": "heuristic"}[partner]
    return [(f"{label} + PE-T {team} {what}", setting, a, b) for what, a, b in pairs]


COMPARISONS += [c for guided_team in GUIDED_TEAMS for c in guided_comparisons(*guided_team)]
# The paper's ablations: the long horizon, fine-tuning alone, and the three policy embeddings.
COMPARISONS += [(name, setting, a, b) for setting in ("3v3", "2v1") for name, a, b in (
    ("IL over the heuristic", "il", "heuristic"),
    ("IL-Long over IL", "il-long", "il"),
    ("IL-FT over IL", "il-ft", "il"),
    ("IL-FT on the paper's label over IL", "il-ft (future)", "il"),
    ("IL-FT on the paper's label over IL-FT on the clicks", "il-ft (future)", "il-ft"),
    ("IL-Long over IL-FT on the paper's label", "il-long", "il-ft (future)"),
    ("IL-Long-FT over IL-Long", "il-long-ft", "il-long"),
    ("IL-Long-FT on the paper's label over IL-Long", "il-long-ft (future)", "il-long"),
    ("IL-Long-FT on the paper's label over IL-Long-FT on the clicks", "il-long-ft (future)", "il-long-ft"),
    ("PE-T before fine-tuning over IL-Long", "pe-t (before fine-tuning)", "il-long"),
    ("PE-T on the paper's label over IL-Long", "pe-t (future)", "il-long"),
    ("PE-T on the paper's label over PE-T on the clicks", "pe-t (future)", "pe-t"),
    ("PE-T on the paper's label over before fine-tuning", "pe-t (future)", "pe-t (before fine-tuning)"),
    ("PE-T on the clicks over before fine-tuning", "pe-t", "pe-t (before fine-tuning)"),
    ("PE-N over IL-Long", "pe-n", "il-long"),
    ("PE-H over IL-Long", "pe-h", "il-long"),
    ("PE-T over PE-N", "pe-t", "pe-n"),
    ("PE-T over PE-H", "pe-t", "pe-h"),
    ("PE-N on the paper's label over IL-Long", "pe-n (future)", "il-long"),
    ("PE-N on the paper's label over PE-N on the clicks", "pe-n (future)", "pe-n"),
    ("PE-T over PE-N, each on the paper's label", "pe-t (future)", "pe-n (future)"),
    ("PE-H on the paper's label over IL-Long", "pe-h (future)", "il-long"),
    ("PE-H on the paper's label over PE-H on the clicks", "pe-h (future)", "pe-h"),
    ("PE-T over PE-H, each on the paper's label", "pe-t (future)", "pe-h (future)"),
)]
# Each partner beside IL-Long, against IL-Long alone.
COMPARISONS += [(f"IL-Long + {label} {team} over IL-Long", setting, mix_row(m, team), "il-long")
                for m, label in (("il-long-ft", "IL-Long-FT"), ("pe-n", "PE-N"), ("pe-h", "PE-H"))
                for setting, team in MIX_TEAMS]

COMPARISONS += [
    ("IL-Long + IL-Long-FT 2+1, IL-Long-FT on the paper's label, over IL-Long", "3v3",
     "il-long+il-long-ft (future)", "il-long"),
    ("IL-Long + IL-Long-FT 2+1, IL-Long-FT on the clicks over on the paper's label", "3v3",
     "il-long+il-long-ft", "il-long+il-long-ft (future)"),
]

# The paper's ranking beside IL-Long: PE-T's team against PE-N's, PE-H's and IL-Long-FT's.
COMPARISONS += [(f"IL-Long + PE-T {team}{said} over IL-Long + {label} {team}", setting, f"il-long+pe-t{variant}",
                 mix_row(m, team))
                for m, label in (("pe-n", "PE-N"), ("pe-h", "PE-H"), ("il-long-ft", "IL-Long-FT"))
                for setting, team in MIX_TEAMS if team != "1+2"
                for variant, said in (("", ""), (" (future)", ", PE-T on the paper's label"))]


def write(path, rows):
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    tmp.rename(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--curve", default="work/curve")
    ap.add_argument("--scale", default="work/scale")
    ap.add_argument("--out", default="results/cpu")
    ap.add_argument("--seeds", default="42 43 44")
    ap.add_argument("--study", help="a scripts/seed_runs folder (instead of --curve and --scale)")
    ap.add_argument("--tag", default="", help="with --study: the rows' episode tag, e.g. _3x50 (none: 3 x 150)")
    ap.add_argument("--prefix", default="seeds",
                    help="the output files' stem: PREFIX_table.csv, PREFIX_comparisons.csv")
    args = ap.parse_args()
    seeds = args.seeds.split()
    if args.study:
        found = rows_of_study(pathlib.Path(args.study), args.tag)
    else:
        found = rows_of(pathlib.Path(args.curve), pathlib.Path(args.scale))
    table, by_row = [], {}
    for (setting, policy, team), path_of in found.items():
        have = [s for s in seeds if path_of(s).exists()]
        if not have:
            continue
        rates = [100 * json.loads(path_of(s).read_text())["success_mean"] for s in have]
        by_row[(setting, policy)] = (have, path_of)
        table.append(dict(setting=setting, policy=policy, team=team, train_seeds=" ".join(have),
                          mean=f"{statistics.mean(rates):.1f}",
                          spread=f"{statistics.stdev(rates):.1f}" if len(rates) > 1 else "",
                          per_seed=" ".join(f"{r:.1f}" for r in rates)))
    if not table:
        sys.exit("seed_study: no evaluation JSON found for any row")
    comparisons = []
    for name, setting, a, b in COMPARISONS:
        if (setting, a) not in by_row or (setting, b) not in by_row:
            continue
        (sa, pa), (sb, pb) = by_row[(setting, a)], by_row[(setting, b)]
        both = [s for s in sa if s in sb]
        pairs = []
        for s in both:
            xa, xb = hns_stats.outcomes(pa(s))[1], hns_stats.outcomes(pb(s))[1]
            if set(xa) != set(xb):
                sys.exit(f"{pa(s)} and {pb(s)} are not the same episodes")
            pairs.append((xa, xb))
        (d, h, n, _, _), own = hns_stats.pooled(pairs)
        resolved, agrees = hns_stats.resolved(d, h), hns_stats.sign_agrees(own, d)
        comparisons.append(dict(comparison=name, setting=setting, train_seeds=" ".join(both), diff=f"{100 * d:.1f}",
                                ci95=f"{100 * h:.1f}", pairs=n, resolved="yes" if resolved else "no",
                                sign_agrees="yes" if agrees else "no",
                                claim="yes" if hns_stats.claim(d, h, own) else "no",
                                per_seed=" ".join(f"{100 * x:+.1f}" for x in own)))
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write(out / f"{args.prefix}_table.csv", table)
    if comparisons:
        write(out / f"{args.prefix}_comparisons.csv", comparisons)
    for r in table:
        print(f"{r['setting']} {r['policy']:<36} {r['mean']:>5} ± {r['spread'] or '-':<4} "
              f"seeds {r['train_seeds']}: {r['per_seed']}")
    for c in comparisons:
        print(f"{c['setting']} {c['comparison']:<50} {c['diff']:>6} ± {c['ci95']} ({c['pairs']} pairs) "
              f"resolved={c['resolved']} sign_agrees={c['sign_agrees']} claim={c['claim']} per seed {c['per_seed']}")


if __name__ == "__main__":
    main()
