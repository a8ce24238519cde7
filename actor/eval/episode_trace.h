// Every step of an evaluation episode, for the diagnosis of where a policy flies and what its
// invalid actions run into (docs/evaluation.md, "Step traces"). One EpisodeTrace observes one
// episode (runner.h); qs-eval --trace writes the rows of all episodes to steps.csv.
//
//   seed,t,action,invalid,x,y,z,yaw,hit
//   t: 1-based step; x, y, z, yaw: the pose after the step (for an invalid action, where the drone
//   stayed); hit: for an invalid action, the kind of the solid nearest to the swept sphere of the
//   intended move (floor, ceiling, outer-wall, wall, blocker, box), else empty.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "actor/eval/runner.h"
#include "actor/world/world.h"

namespace qs {

struct TraceRow {
  uint64_t seed = 0;
  int t = 0, action = 0;
  bool invalid = false;
  Pose pose;
  const char* hit = "";  // SolidKindName of what the invalid move touched first, "" if valid
};

// "floor", "ceiling", "outer-wall", "wall", "blocker", "box".
const char* SolidKindName(SolidKind kind);

// The solid that the sphere of `radius` swept from `from` to `to` comes closest to among those it
// touches (distance <= radius), or nullptr when the move touches nothing.
const Solid* FirstSolidHit(const World& world, const Eigen::Vector3f& from, const Eigen::Vector3f& to, float radius);

class EpisodeTrace final : public EpisodeObserver {
 public:
  explicit EpisodeTrace(std::vector<TraceRow>* out) : out_(out) {}
  void OnReset(const SearchEnv& env) override;
  void OnStep(const SearchEnv& env, int action, const StepResult& result) override;
  void OnEnd(const SearchEnv&) override {}

 private:
  std::vector<TraceRow>* out_;
  Pose last_;
};

// steps.csv, episodes in the given order, each episode's steps in order.
void WriteTraceCsv(const std::string& path, const std::vector<std::vector<TraceRow>>& episodes);

}  // namespace qs
