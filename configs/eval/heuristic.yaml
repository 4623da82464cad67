# The paper's evaluation protocol: 3 seeds x 150 episodes (seeds 1000.. in the eval stream).
eval:
  setting: 3v3
  seeds: 3
  first_seed: 1000
  episodes: 150
  policy: heuristic
