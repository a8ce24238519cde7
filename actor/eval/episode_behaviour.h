// What a policy did in an episode, measured from the episode itself for the failure analysis of
// the thesis's §5.2 (stuck, oscillating, a room left unexplored), so that failures are counted
// from the records, not by eye. One EpisodeBehaviour observes one episode (runner.h).
//
//   longest_invalid_run   most consecutive invalid actions (the move would have collided)
//   longest_still_run     most consecutive steps without the position changing (turning on the
//                         spot, hovering, or bumping into something)
//   longest_oscillation   most consecutive steps alternating between an action and its inverse
//                         (yaw left / yaw right, up / down): A B A B ... counts its length
//   room_entropy          each room's mean belief entropy (bits) over its observable cells at
//                         the end; a room above kUnexploredBits is "unexplored"
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "actor/eval/runner.h"

namespace qs {

struct Behaviour {
  uint64_t seed = 0;
  int steps = 0;
  int longest_invalid_run = 0;
  int longest_still_run = 0;
  int longest_oscillation = 0;
  std::vector<float> room_entropy;  // per room of World::rooms, at the end

  static constexpr float kUnexploredBits = 0.5f;  // half the 1 bit every cell starts with
  int rooms_unexplored() const;
};

// The categories the failure analysis counts (docs/evaluation.md): stuck when the drone stays in
// place for a quarter of the budget, oscillating when it alternates for 16 steps or more.
struct BehaviourThresholds {
  double stuck_fraction = 0.25;  // of the episode's steps
  int oscillation_steps = 16;
};
bool IsStuck(const Behaviour& b, const BehaviourThresholds& t = {});
bool IsOscillating(const Behaviour& b, const BehaviourThresholds& t = {});

class EpisodeBehaviour final : public EpisodeObserver {
 public:
  explicit EpisodeBehaviour(Behaviour* out) : out_(out) {}
  void OnReset(const SearchEnv& env) override;
  void OnStep(const SearchEnv& env, int action, const StepResult& result) override;
  void OnEnd(const SearchEnv& env) override;

 private:
  Behaviour* out_;
  Pose last_;
  int invalid_run_ = 0, still_run_ = 0, osc_run_ = 0, prev_action_ = -1;
};

// behaviour.csv: seed,steps,longest_invalid_run,longest_still_run,longest_oscillation,
// rooms_unexplored,stuck,oscillating,room_entropy (room values joined by ';').
void WriteBehaviourCsv(const std::string& path, const std::vector<Behaviour>& rows);

}  // namespace qs
