// Privileged greedy baseline (thesis §5.2): a one-step next-best-view policy with full knowledge
// of the world. For each of the 6 actions it asks SearchEnv::PreviewAction what the step would do
// with the real scene: whether the move collides, the depth image it would see and the mutual
// information that observation would give on the current belief (computed without changing the
// belief). It takes the valid action with the largest gain.
//
// Tie-break (exactly equal gains, e.g. two moves seeing the same cells, or nothing left to gain
// in view): the first in kGreedyPreference = forward, yaw left, yaw right, up, down, nothing.
// Moves that change the view come first and "nothing" last because the state is deterministic:
// a tie that picked "nothing" would repeat at every later step and freeze the drone for the rest
// of the episode, and one that picked up/down before yaw would oscillate between ceiling and
// floor when the view holds nothing new. "Nothing" is never invalid, so an action always exists.
//
// Cost: up to 5 renders per decision (PreviewAction does not re-render an unchanged pose:
// "nothing" and invalid moves reuse the current image) plus the step's own render: ~6-7 per step.
#pragma once

#include <array>

#include "actor/env/observation.h"
#include "actor/env/search_env.h"

namespace qs {

inline constexpr std::array<int, kNumActions> kGreedyPreference = {kForward, kYawLeft, kYawRight, kUp, kDown, kNothing};

struct GreedyDecision {
  int action = kNothing;
  double gain = 0.0;                                     // MI of the chosen action, bits
  std::array<SearchEnv::Preview, kNumActions> previews;  // indexed by action
};

// The greedy action for env's current state. env must be in a running episode. PreviewAction
// leaves the env's belief, pose and noise stream as they were, so Step(decision.action) then
// yields exactly decision.gain.
GreedyDecision GreedyDecide(SearchEnv& env);
inline int GreedyAction(SearchEnv& env) { return GreedyDecide(env).action; }

// The choice rule alone, on given previews (what GreedyDecide applies; exposed for tests).
int GreedyChoose(const std::array<SearchEnv::Preview, kNumActions>& previews);

}  // namespace qs
