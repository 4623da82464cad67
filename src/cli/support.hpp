#pragma once
// What every command body shares: the one-line error, the config a command resolves,
// the checks before it writes, and `guarded`, which turns every error into one line.
#include <filesystem>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hns/config/config.hpp"
#include "hns/config/setting.hpp"
#include "hns/data/dataset.hpp"
#include "hns/eval/collect.hpp"
#include "hns/eval/merge.hpp"
#include "hns/render/gl_context.hpp"
#include "hns/util/files.hpp"
#include "learning.hpp"
#include "outputs.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace hns::cli {

constexpr int kBadInput = 2;

// "hns: error: MESSAGE" on stderr; returns `status`.
int fail(const std::string& message, int status = kBadInput);

// A command's own --setting (the benches'; others set a config key), parsed once here.
Setting setting_option(const std::string& text);

// FLAG as the shorthand of config KEY, said once: given, the user's text becomes the override
// KEY=TEXT, which the config parser converts and checks as it does every override (its help
// placeholder, INT, FLOAT or TEXT, is the key's type). `fallback`: the command's own default,
// applied when the flag is not given and shown in help.
CLI::Option* bind_key(CLI::App& app, const std::string& flag, const std::string& key, CommonOptions& common,
                      const std::string& help, const std::optional<std::string>& fallback = std::nullopt);

// The text a bound flag was given (nothing when it was not), for a command that also reads it.
const std::optional<std::string>& flag_text(const CommonOptions& common, const std::string& flag);

// The command's overrides: its bound flags' in the order they were bound, then the trailing
// ones (which so win). Two given flags of one key (--setting, --settings) are an error.
std::vector<std::string> command_overrides(const CommonOptions& common);

// The config files, then the command's overrides (methods: blocks checked, not applied).
Config resolve(const CommonOptions& common);
// The same for a run of a method (hns train, hns config): its methods: block applies.
Config resolve_run(const CommonOptions& common);

// Fails before any work if the output's folder cannot be made or written.
void check_writable(const std::string& out);

// The first line of an error message (library messages can carry a trace).
std::string first_line(const char* what);

// The files a command reads besides its data: the config file and every run folder
// named by a policy spec ("run", "name=run,...").
std::vector<std::string> spec_inputs(const CommonOptions& common, const std::string& policy_spec = "");

// --shard K/N; throws std::invalid_argument naming the problem.
Shard parse_shard(const std::string& text);

// A dataset's own config, then the command's --config and overrides on top.
Config dataset_config(const DatasetReader& reader, const CommonOptions& common);

// A train run's own config.yaml (the run folder of a run, policy or stage checkpoint
// path; the defaults for another path), then the command's --config and overrides.
Config run_folder_config(const std::string& run_or_checkpoint, const CommonOptions& common);

// Runs a command body: every error becomes one line; bad input exits 2, a bug 1.
template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const OutputError& e) {
    return fail(e.what());
  } catch (const ConfigError& e) {
    return fail(e.what());
  } catch (const DatasetError& e) {
    return fail(e.what());
  } catch (const RenderError& e) {
    return fail(e.what());
  } catch (const MergeError& e) {
    return fail(e.what());
  } catch (const WriteError& e) {
    return fail(e.what());
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return fail(first_line(e.what()));
  } catch (const std::bad_alloc&) {
    return fail("out of memory (a size or count too large for this machine?)");
  } catch (const std::exception& e) {
    if (const auto message = learning_error(e)) return fail(*message);  // a TrainError
    return fail("internal error: " + first_line(e.what()), 1);
  } catch (...) {
    return fail("internal error: an unknown exception (HDF5 or a library below it)", 1);
  }
}

}  // namespace hns::cli
