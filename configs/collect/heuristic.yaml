# D_heuristic as in the paper: the 10 settings, 800 episodes each.
collect:
  settings: all
  episodes: 800
  seed: 0
