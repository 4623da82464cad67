#pragma once
// `hns merge`: the parts of a sharded `collect` or `eval` joined into what one
// process writes.
#include <stdexcept>
#include <string>
#include <vector>

namespace hns {

struct MergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DatasetMergeSummary {
  int episodes = 0;
  long expected = -1;  // the config's collect episodes (settings x episodes); -1 if not a collect
};

// Datasets of one config with disjoint episodes -> `out`, episodes in the order one
// collect writes them (collect.settings in order, then index; others by name).
// Throws MergeError naming the input that does not fit.
DatasetMergeSummary merge_datasets(const std::vector<std::string>& inputs, const std::string& out);

// Eval JSON parts of one config (hns eval --shard K/N) -> the JSON one run writes.
// Every episode of the config's seeds must be in exactly one part.
std::string merge_eval_json(const std::vector<std::string>& inputs);

}  // namespace hns
