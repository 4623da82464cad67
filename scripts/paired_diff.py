"""The difference in success between two evaluations of the same episodes, with its
paired 95% interval: `hns eval` JSONs of two policies (or teams) on the same settings,
seeds and episode counts (the statistics and the claim rule: scripts/hns_stats.py).

    /usr/bin/python3 scripts/paired_diff.py A.json B.json [--common]
    # diff_points=<100 * (A - B)> ci95_points=<half-width> pairs=<n> a=<%> b=<%> resolved=<yes|no>
    # (resolved=yes where the interval excludes 0)

Several training seeds: A1.json B1.json A2.json B2.json ... (one A/B pair per seed) prints
each seed's line, then the pooled one: the interval over the paired games of every seed,
and sign_agrees=<yes|no>, whether each seed's own difference has the pooled one's sign.

--common pairs the episodes both hold (episode (seed, k) starts the same whatever the
count, so a 3 x 50 evaluation pairs with the first 50 of each seed of a 3 x 150 one; learned
seekers act in one batch across the episodes in flight, so their games may differ in the
last bits of fp32 between counts); without it, evaluations of different episodes are refused.
"""
import sys

import hns_stats  # beside this script: a script's own folder is on sys.path


def line(mean, half, n, ra, rb):
    return (f"diff_points={100 * mean:.1f} ci95_points={100 * half:.1f} pairs={n} a={100 * ra:.1f} "
            f"b={100 * rb:.1f} resolved={'yes' if hns_stats.resolved(mean, half) else 'no'}")


def main():
    args = [a for a in sys.argv[1:] if a != "--common"]
    common = len(args) < len(sys.argv) - 1
    if len(args) < 2 or len(args) % 2:
        sys.exit(__doc__)
    pairs = [hns_stats.pair_of(args[i], args[i + 1], common) for i in range(0, len(args), 2)]
    if len(pairs) == 1:
        print(line(*hns_stats.paired(*pairs[0])))
        return
    total, own = hns_stats.pooled(pairs)
    for k, (a, b) in enumerate(pairs):
        print(f"seed {k + 1} ({args[2 * k]}): {line(*hns_stats.paired(a, b))}")
    agrees = hns_stats.sign_agrees(own, total[0])
    print(f"pooled: {line(*total)} train_seeds={len(pairs)} sign_agrees={'yes' if agrees else 'no'}")


if __name__ == "__main__":
    main()
