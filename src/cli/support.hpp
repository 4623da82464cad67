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

namespace hns::cli {

constexpr int kBadInput = 2;

// "hns: error: MESSAGE" on stderr; returns `status`.
int fail(const std::string& message, int status = kBadInput);

// A command's own --setting (the benches'; others set a config key), parsed once here.
Setting setting_option(const std::string& text);

// Flags are overrides of config keys, applied after the file and before trailing ones.
Config resolve(const CommonOptions& common, std::vector<std::string> flag_overrides);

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
