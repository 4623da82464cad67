hns_module(policy SOURCES navigator.cpp heuristic_seeker.cpp heuristic_hider.cpp team.cpp rollout.cpp episode.cpp seeker_policy.cpp
  collaboration.cpp
  DEPS hns_sim)
