#pragma once
// Which config keys may differ when a run is resumed: those that do not shape its
// result (worker threads, torch threads, device) and the episode counts (a dataset
// may be extended). Everything else must match, and the first key that does not is
// named.
#include <optional>
#include <string>
#include <vector>

namespace hns {

// Keys ("section.key") a resume may change without changing what is written.
const std::vector<std::string>& resume_free_keys();

// A training run's resume may also change the evaluation section: no key of it
// shapes the weights (eval.precision is how a trained policy acts later).
std::vector<std::string> run_resume_free_keys();

// A dataset's resume may also change the training section (no collection reads it)
// and, where only heuristic seekers collected it (collect.policy in `stored_yaml`),
// the evaluation section: eval.precision shapes a learned driver's moves only.
std::vector<std::string> dataset_resume_free_keys(const std::string& stored_yaml);

// The first key whose value differs between two resolved configs (YAML text, as
// to_yaml writes it), ignoring `ignored` (an entry ending in "." ignores a whole
// section, e.g. "eval."); nullopt when they agree. The message reads
// "collect.seed: 0 in the file, 3 now".
std::optional<std::string> first_config_difference(const std::string& stored_yaml, const std::string& current_yaml,
                                                   const std::vector<std::string>& ignored);

}  // namespace hns
