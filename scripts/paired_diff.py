"""The difference in success between two evaluations of the same episodes, with its
paired 95% interval: `hns eval` JSONs of two policies (or teams) on the same settings,
seeds and episode counts. Each episode (seed, index) is one pair; the interval is
mean(d) +- 1.96 * sd(d) / sqrt(n) over the per-episode differences d in {-1, 0, 1}.

    /usr/bin/python3 scripts/paired_diff.py A.json B.json [--common]
    # diff_points=<100 * (A - B)> ci95_points=<half-width> pairs=<n> a=<%> b=<%> resolved=<yes|no>

Several training seeds: A1.json B1.json A2.json B2.json ... (one A/B pair per seed) prints
each seed's line, then the pooled one: the interval over the paired games of every seed,
and sign_agrees=<yes|no>, whether each seed's own difference has the pooled one's sign.
A difference over training seeds is a claim only where it is resolved and the signs agree.

--common pairs the episodes both hold (episode (seed, k) starts the same whatever the
count, so a 3 x 50 evaluation pairs with the first 50 of each seed of a 3 x 150 one; learned
seekers act in one batch across the episodes in flight, so their games may differ in the
last bits of fp32 between counts); without it, evaluations of different episodes are refused.

`resolved=yes` where the interval excludes 0: only then is the difference a claim.
"""
import json
import math
import sys


def outcomes(path):
    with open(path) as f:
        data = json.load(f)
    if "episodes" not in data:
        sys.exit(f"{path}: no per-episode outcomes (an hns eval JSON lists them under 'episodes')")
    return data.get("setting"), {(e["seed"], e["episode"]): 1.0 if e["success"] else 0.0 for e in data["episodes"]}


def paired(a, b):
    keys = sorted(set(a) & set(b))
    d = [a[k] - b[k] for k in keys]
    n = len(d)
    mean = sum(d) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1)) if n > 1 else float("inf")
    return mean, 1.96 * sd / math.sqrt(n), n, sum(a[k] for k in keys) / n, sum(b[k] for k in keys) / n


def pair_of(path_a, path_b, common):
    """The two evaluations' outcomes, checked to be of the same episodes."""
    (sa, a), (sb, b) = outcomes(path_a), outcomes(path_b)
    if sa != sb:
        sys.exit(f"{path_a} is {sa} and {path_b} is {sb}: not the same episodes")
    if not set(a) & set(b) or (set(a) != set(b) and not common):
        sys.exit(f"{path_a} and {path_b} hold different (seed, episode) pairs: "
                 f"{len(set(a) ^ set(b))} in one only (--common pairs those both hold)")
    return a, b


def line(mean, half, n, ra, rb):
    resolved = "yes" if abs(mean) > half else "no"
    return (f"diff_points={100 * mean:.1f} ci95_points={100 * half:.1f} pairs={n} a={100 * ra:.1f} "
            f"b={100 * rb:.1f} resolved={resolved}")


def pooled(pairs):
    """Several training seeds' (A, B) outcomes: the paired statistics over all their games (each
    seed's keyed apart by its place) and each seed's own difference."""
    pooled_a = {(k,) + key: v for k, (a, _) in enumerate(pairs) for key, v in a.items()}
    pooled_b = {(k,) + key: v for k, (_, b) in enumerate(pairs) for key, v in b.items()}
    return paired(pooled_a, pooled_b), [paired(a, b)[0] for a, b in pairs]


def main():
    args = [a for a in sys.argv[1:] if a != "--common"]
    common = len(args) < len(sys.argv) - 1
    if len(args) < 2 or len(args) % 2:
        sys.exit(__doc__)
    pairs = [pair_of(args[i], args[i + 1], common) for i in range(0, len(args), 2)]
    if len(pairs) == 1:
        print(line(*paired(*pairs[0])))
        return
    total, own = pooled(pairs)
    for k, (a, b) in enumerate(pairs):
        print(f"seed {k + 1} ({args[2 * k]}): {line(*paired(a, b))}")
    agrees = all(d * total[0] > 0 for d in own)
    print(f"pooled: {line(*total)} train_seeds={len(pairs)} sign_agrees={'yes' if agrees else 'no'}")


if __name__ == "__main__":
    main()
