#pragma once
// Who drives each agent of an episode, physics step by physics step.
//
// Every seeker has a controller slot: its own heuristic, a human, or a learned
// policy. A human or learned policy acts by giving the seeker a waypoint (at the
// decision rate); the navigator then drives it there, and on arrival the seeker's
// own heuristic resumes. Hiders always run the heuristic hider.
#include <cstdint>
#include <optional>
#include <vector>

#include "hns/policy/heuristic_hider.hpp"
#include "hns/policy/heuristic_seeker.hpp"
#include "hns/policy/navigator.hpp"

namespace hns {

// Stored in datasets as uint8.
// Perturbed: a random heading given during collection (collect.perturb); those
// steps are not the heuristic's choice, so plain imitation leaves them out.
enum class ControllerKind : uint8_t { Own = 0, Human = 1, Learned = 2, Perturbed = 3 };

struct SeekerSlot {
  ControllerKind kind = ControllerKind::Own;
  std::optional<Vec2> waypoint;  // the navigator's target while not Own
};

class TeamController {
 public:
  explicit TeamController(const World& world);

  // Desired headings of every seeker and hider for the next physics step.
  void headings(const World& world, std::vector<double>& seekers, std::vector<double>& hiders);

  // Runs up to `physics_steps` physics steps of `world` (fewer once its episode is
  // over), every agent heading where this team sends it: the step loop of episodes,
  // rollouts and the planner's look-ahead.
  void advance(World& world, int physics_steps);

  // Gives seeker i a waypoint (pushed out to the navigator's minimum distance).
  void command(const World& world, int seeker, const Vec2& target, ControllerKind kind);
  // Hands seeker i back to its own heuristic.
  void release(int seeker);
  // Hands every seeker back (rollouts of the heuristic team).
  void release_all();

  const std::vector<SeekerSlot>& slots() const { return slots_; }

 private:
  std::vector<HeuristicSeeker> seekers_;
  std::vector<HeuristicHider> hiders_;
  std::vector<SeekerSlot> slots_;
  std::vector<double> seeker_headings_, hider_headings_;  // advance()'s scratch
};

}  // namespace hns
