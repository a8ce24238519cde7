#include "actor/eval/episode_trace.h"

#include <cstdio>
#include <limits>

#include "actor/eval/results_io.h"
#include "actor/sim/collision.h"

namespace qs {

const char* SolidKindName(SolidKind kind) {
  switch (kind) {
    case SolidKind::kFloor: return "floor";
    case SolidKind::kCeiling: return "ceiling";
    case SolidKind::kOuterWall: return "outer-wall";
    case SolidKind::kWall: return "wall";
    case SolidKind::kBlocker: return "blocker";
    case SolidKind::kBox: return "box";
  }
  return "unknown";
}

const Solid* FirstSolidHit(const World& world, const Eigen::Vector3f& from, const Eigen::Vector3f& to, float radius) {
  const Solid* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  const double r2 = double{radius} * radius;
  for (const Solid& s : world.solids) {
    const double d2 = SegmentSolidDistanceSq(from.cast<double>(), to.cast<double>(), s);
    if (d2 <= r2 && d2 < best) {
      best = d2;
      nearest = &s;
    }
  }
  return nearest;
}

void EpisodeTrace::OnReset(const SearchEnv& env) {
  out_->clear();
  last_ = env.pose();
}

void EpisodeTrace::OnStep(const SearchEnv& env, int action, const StepResult& r) {
  TraceRow row;
  row.seed = env.world().seed;
  row.t = r.info.step;
  row.action = action;
  row.invalid = r.info.invalid;
  row.pose = r.info.pose;
  if (r.info.invalid) {
    const Pose target = ApplyAction(last_, action, env.config().drone());
    const Solid* hit = FirstSolidHit(env.world(), last_.position, target.position, env.collision().radius());
    // The env found the move invalid, so some solid is within the radius; "unknown" would mean
    // the two collision checks disagree.
    row.hit = hit ? SolidKindName(hit->kind) : "unknown";
  }
  out_->push_back(row);
  last_ = r.info.pose;
}

void WriteTraceCsv(const std::string& path, const std::vector<std::vector<TraceRow>>& episodes) {
  std::string out = "seed,t,action,invalid,x,y,z,yaw,hit\n";
  char buf[160];
  for (const auto& rows : episodes) {
    for (const TraceRow& r : rows) {
      std::snprintf(buf, sizeof buf, "%llu,%d,%d,%d,%.3f,%.3f,%.3f,%.4f,%s\n", static_cast<unsigned long long>(r.seed), r.t,
                    r.action, r.invalid ? 1 : 0, r.pose.position.x(), r.pose.position.y(), r.pose.position.z(),
                    r.pose.yaw, r.hit);
      out += buf;
    }
  }
  WriteTextFile(path, out);
}

}  // namespace qs
