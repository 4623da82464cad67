#pragma once
// What the commands ask of the learning module, said once: learning.cpp answers with
// LibTorch, no_learning.cpp (a build without it) says in one line that it needs it.
// The learning commands themselves (run_train, ...) are declared in commands.hpp.
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hns/config/config.hpp"
#include "hns/policy/seeker_policy.hpp"

namespace hns::cli {

bool has_learning();

// How --policy's runs are loaded (without LibTorch: an error naming the run).
PolicyLoader policy_loader(const Config& cfg);

// The one line of a learning error (TrainError), or nothing for other exceptions.
std::optional<std::string> learning_error(const std::exception& e);

// A method's stages in training order (empty without LibTorch).
std::vector<std::string> method_stage_order(Method method);

// A checkpoint's header as one-line JSON (nothing without LibTorch).
std::optional<std::string> checkpoint_header(const std::string& path);

// hns export --format robomimic: hns train's samples of one dataset in robomimic's layout.
int export_robomimic_file(const std::string& data, const std::string& out, const Config& cfg, const ExportOptions& o);

}  // namespace hns::cli
