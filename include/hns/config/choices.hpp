#pragma once
// Every config choice as an enum class with its name table, in one place: the
// config's visitor parses and prints them through these tables (yaml_io.hpp), and
// code compares the enums, never the strings.
//
// Works with: config.hpp (the fields), yaml_io.hpp (reading and writing them).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace hns {

// The names of a choice enum's values 0..N-1, in order: specialised beside each enum.
template <class E>
struct ChoiceNames;

// Declares a choice enum and its name table in one line, so the two cannot drift.
#define HNS_CHOICE(Enum, ...)                       \
  template <>                                       \
  struct ChoiceNames<Enum> {                        \
    static constexpr std::array names{__VA_ARGS__}; \
  }

// sim.obstacles.layout, sim.obstacles.placement, sim.noise.pose_agents.
enum class ObstacleLayout { Quadrants, Scatter };
HNS_CHOICE(ObstacleLayout, "quadrants", "scatter");
enum class ObstaclePlacement { Grid, Uniform };
HNS_CHOICE(ObstaclePlacement, "grid", "uniform");
enum class PoseAgents { All, Seekers, Hiders };
HNS_CHOICE(PoseAgents, "all", "seekers", "hiders");

// observation.reveal, collect.label.
enum class Reveal { Square, LineOfSight };
HNS_CHOICE(Reveal, "square", "line_of_sight");
enum class CollectLabel { None, Rollout };
HNS_CHOICE(CollectLabel, "none", "rollout");

// eval.precision (how learned policies act) and {eval,train}.small_convs.
enum class ActPrecision { Fp32, Bf16, Int8 };
HNS_CHOICE(ActPrecision, "fp32", "bf16", "int8");
enum class SmallConvs { Dense, Kernels };
HNS_CHOICE(SmallConvs, "dense", "kernels");

// train.*: the method and the options of its training.
enum class Method { Il, IlLong, IlFt, IlLongFt, PeN, PeH, PeT };
HNS_CHOICE(Method, "il", "il-long", "il-ft", "il-long-ft", "pe-n", "pe-h", "pe-t");
enum class Targets { World, Relative, Direction };
HNS_CHOICE(Targets, "world", "relative", "direction");
enum class TeamFrame { Reference, Own };
HNS_CHOICE(TeamFrame, "reference", "own");
enum class PetHead { Features, Team };
HNS_CHOICE(PetHead, "features", "team");
enum class HeadEncoders { Frozen, Trained };
HNS_CHOICE(HeadEncoders, "frozen", "trained");
enum class LrSchedule { Constant, Cosine };
HNS_CHOICE(LrSchedule, "constant", "cosine");
enum class Augment { None, Dihedral };
HNS_CHOICE(Augment, "none", "dihedral");
enum class DeviceKind { Cpu, Cuda };
HNS_CHOICE(DeviceKind, "cpu", "cuda");
enum class TrainPrecision { Fp32, Bf16, Auto };
HNS_CHOICE(TrainPrecision, "fp32", "bf16", "auto");
enum class SampleMode { Auto, Memory, Stream };
HNS_CHOICE(SampleMode, "auto", "memory", "stream");
enum class HumanTarget { Future, Waypoint };
HNS_CHOICE(HumanTarget, "future", "waypoint");
enum class FinetuneEncoder { None, Layer4, All };
HNS_CHOICE(FinetuneEncoder, "none", "layer4", "all");

// guide.operator, guide.planner_view.
enum class OperatorKind { Human, Scripted, Planner };
HNS_CHOICE(OperatorKind, "human", "scripted", "planner");
enum class PlannerView { Full, Team };
HNS_CHOICE(PlannerView, "full", "team");

#undef HNS_CHOICE

// A choice's name, as configs, logs and outputs write it.
template <class E>
std::string choice_name(E value) {
  return ChoiceNames<E>::names[static_cast<std::size_t>(value)];
}

// The choice of that name; nullopt for any other text.
template <class E>
std::optional<E> parse_choice(std::string_view text) {
  const auto& names = ChoiceNames<E>::names;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (text == names[i]) return static_cast<E>(i);
  return std::nullopt;
}

// "a, b, c": the allowed names, for error messages.
template <class E>
std::string choice_list() {
  std::string listed;
  for (const char* name : ChoiceNames<E>::names) listed += (listed.empty() ? "" : ", ") + std::string(name);
  return listed;
}

}  // namespace hns
