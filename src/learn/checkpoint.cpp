#include "checkpoint.hpp"

#include <filesystem>

#include "hns/util/files.hpp"

#include "hns/learn/train.hpp"

namespace hns {

namespace {
const char* kind_name(NetKind k) { return k == NetKind::Single ? "single" : k == NetKind::PeN ? "pe-n" : "pe-h"; }
NetKind kind_of(const std::string& s) {
  if (s == "single") return NetKind::Single;
  if (s == "pe-n") return NetKind::PeN;
  if (s == "pe-h") return NetKind::PeH;
  throw TrainError("unknown network kind '" + s + "'");
}
}  // namespace

nlohmann::json CheckpointMeta::to_json() const {
  nlohmann::json j = {{"format", "hns-checkpoint"}, {"method", method}, {"stage", stage},   {"kind", kind_name(kind)},
                      {"outputs", outputs},         {"frames", frames}, {"size", size},     {"channels", channels},
                      {"frame_spacing", frame_spacing}, {"targets", choice_name(targets)}, {"epoch", epoch}, {"best_val", best_val}};
  // Only direction policies carry their step (older headers stay byte for byte).
  if (targets == Targets::Direction) j["direction_step"] = direction_step;
  return j;
}

CheckpointMeta CheckpointMeta::from_json(const nlohmann::json& j) {
  if (j.value("format", "") != "hns-checkpoint") throw TrainError("not an hns checkpoint");
  CheckpointMeta m;
  m.method = j.at("method");
  m.stage = j.at("stage");
  m.kind = kind_of(j.at("kind"));
  m.outputs = j.at("outputs");
  m.frames = j.at("frames");
  m.size = j.at("size");
  m.channels = j.at("channels");
  m.frame_spacing = j.value("frame_spacing", 5);
  // An unknown targets name fails the range check below, named as it is written.
  const std::string targets = j.value("targets", "world");
  const std::optional<Targets> parsed_targets = parse_choice<Targets>(targets);
  m.targets = parsed_targets.value_or(Targets::World);
  m.direction_step = j.value("direction_step", 0.5);
  m.epoch = j.value("epoch", 0);
  m.best_val = j.value("best_val", 0.0);
  // Checked before a network is built from it: a forged header must not allocate.
  auto in = [](long v, long lo, long hi) { return v >= lo && v <= hi; };
  if (!in(m.outputs, 1, 64) || !in(m.frames, 1, 64) || !in(m.size, 8, 4096) || m.channels != 4 * m.frames ||
      !in(m.frame_spacing, 1, 1000) ||
      !parsed_targets ||
      !(m.direction_step > 0 && m.direction_step <= 100))
    throw TrainError("checkpoint header out of range (outputs " + std::to_string(m.outputs) + ", frames " +
                     std::to_string(m.frames) + ", size " + std::to_string(m.size) + ", channels " +
                     std::to_string(m.channels) + ", targets " + targets + ")");
  return m;
}

namespace {

// Module::save with every tensor in the standard contiguous layout, so a
// checkpoint is the same file whatever layout the network trained in.
void save_contiguous(const torch::nn::Module& module, torch::serialize::OutputArchive& archive) {
  for (const auto& p : module.named_parameters(false)) archive.write(p.key(), p.value().contiguous());
  for (const auto& b : module.named_buffers(false)) archive.write(b.key(), b.value().contiguous(), true);
  for (const auto& child : module.named_children()) {
    if (!child.value()->is_serializable()) continue;
    torch::serialize::OutputArchive child_archive(archive.compilation_unit());
    save_contiguous(*child.value(), child_archive);
    archive.write(child.key(), child_archive);
  }
}

}  // namespace

std::string checkpoint_bytes(PolicyNet& net, const CheckpointMeta& meta) {
  torch::serialize::OutputArchive archive;
  save_contiguous(*net, archive);
  archive.write("hns_meta", c10::IValue(meta.to_json().dump()));
  // Serialised to memory, then written with checked writes: a short write on a full
  // disk is a WriteError, never LibTorch's file writer throwing from its destructor.
  std::string bytes;
  archive.save_to([&bytes](const void* data, size_t n) {
    bytes.append(static_cast<const char*>(data), n);
    return n;
  });
  return bytes;
}

void save_checkpoint(const std::string& path, PolicyNet& net, const CheckpointMeta& meta) {
  write_file_atomically(path, checkpoint_bytes(net, meta));
}

CheckpointMeta read_checkpoint_meta(const std::string& path) {
  if (!std::filesystem::exists(path)) throw TrainError(path + ": no such checkpoint");
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    c10::IValue value;
    if (!archive.try_read("hns_meta", value)) throw TrainError(path + ": not an hns checkpoint (no header)");
    try {
      return CheckpointMeta::from_json(nlohmann::json::parse(value.toStringRef()));
    } catch (const TrainError& e) {
      throw TrainError(path + ": " + e.what());
    }
  } catch (const c10::Error&) {
    throw TrainError(path + ": corrupt or not a checkpoint");
  } catch (const nlohmann::json::exception&) {
    throw TrainError(path + ": unreadable checkpoint header");
  }
}

PolicyNet load_checkpoint(const std::string& path, CheckpointMeta* meta_out) {
  const CheckpointMeta meta = read_checkpoint_meta(path);
  PolicyNet net(meta.kind, meta.channels, meta.outputs);
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path);
    net->load(archive);
  } catch (const c10::Error&) {
    throw TrainError(path + ": parameters do not match its header");
  }
  if (meta_out) *meta_out = meta;
  return net;
}

std::string checkpoint_summary(const std::string& path) { return read_checkpoint_meta(path).to_json().dump(); }

std::string policy_file(const std::string& where) {
  return std::filesystem::is_directory(where) ? where + "/policy.pt" : where;
}

void check_input_spec(const CheckpointMeta& m, const ObservationConfig& obs, const std::string& file) {
  if (m.size == obs.size && m.frames == obs.frames && m.frame_spacing == obs.frame_spacing) return;
  throw TrainError(file + ": trained on " + std::to_string(m.frames) + " frames of " + std::to_string(m.size) + "x" +
                   std::to_string(m.size) + " (spacing " + std::to_string(m.frame_spacing) +
                   "), but the config gives observation.frames=" + std::to_string(obs.frames) +
                   " size=" + std::to_string(obs.size) + " frame_spacing=" + std::to_string(obs.frame_spacing));
}

void copy_parameters(torch::nn::Module& dst, const torch::nn::Module& src) {
  torch::NoGradGuard no_grad;
  auto src_params = src.named_parameters(true);
  for (auto& p : dst.named_parameters(true)) p.value().copy_(src_params[p.key()]);
  auto src_buffers = src.named_buffers(true);
  for (auto& b : dst.named_buffers(true)) b.value().copy_(src_buffers[b.key()]);
}

}  // namespace hns
