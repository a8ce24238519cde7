#include "actor/eval/episode_behaviour.h"

#include <algorithm>
#include <cstdio>

#include "actor/eval/results_io.h"

namespace qs {
namespace {

// The action that undoes a (yaw left <-> right, up <-> down), or -1.
int Inverse(int a) {
  switch (a) {
    case kYawLeft: return kYawRight;
    case kYawRight: return kYawLeft;
    case kUp: return kDown;
    case kDown: return kUp;
    default: return -1;
  }
}

}  // namespace

int Behaviour::rooms_unexplored() const {
  return static_cast<int>(std::count_if(room_entropy.begin(), room_entropy.end(),
                                        [](float h) { return h > kUnexploredBits; }));
}

bool IsStuck(const Behaviour& b, const BehaviourThresholds& t) {
  return b.steps > 0 && b.longest_still_run >= t.stuck_fraction * b.steps;
}

bool IsOscillating(const Behaviour& b, const BehaviourThresholds& t) {
  return b.longest_oscillation >= t.oscillation_steps;
}

void EpisodeBehaviour::OnReset(const SearchEnv& env) {
  *out_ = Behaviour{};
  out_->seed = env.world().seed;
  last_ = env.pose();
}

void EpisodeBehaviour::OnStep(const SearchEnv& env, int action, const StepResult& r) {
  Behaviour& b = *out_;
  ++b.steps;
  invalid_run_ = r.info.invalid ? invalid_run_ + 1 : 0;
  still_run_ = (r.info.pose.position - last_.position).norm() < 1e-4f ? still_run_ + 1 : 0;
  osc_run_ = prev_action_ >= 0 && action == Inverse(prev_action_) ? (osc_run_ ? osc_run_ + 1 : 2) : 0;
  b.longest_invalid_run = std::max(b.longest_invalid_run, invalid_run_);
  b.longest_still_run = std::max(b.longest_still_run, still_run_);
  b.longest_oscillation = std::max(b.longest_oscillation, osc_run_);
  prev_action_ = action;
  last_ = r.info.pose;
  (void)env;
}

void EpisodeBehaviour::OnEnd(const SearchEnv& env) {
  const BeliefMap& belief = env.belief();
  const float c = belief.cell_size();
  for (const Rect& room : env.world().rooms) {
    double sum = 0;
    int n = 0;
    for (int j = 0; j < belief.ny(); ++j) {
      for (int i = 0; i < belief.nx(); ++i) {
        const float x = (i + 0.5f) * c, y = (j + 0.5f) * c;  // the cell's centre
        const int cell = j * belief.nx() + i;
        if (x < room.x0 || x >= room.x1 || y < room.y0 || y >= room.y1 || !belief.observable(cell)) continue;
        sum += belief.entropy()[cell];
        ++n;
      }
    }
    out_->room_entropy.push_back(n ? static_cast<float>(sum / n) : 0.0f);
  }
}

void WriteBehaviourCsv(const std::string& path, const std::vector<Behaviour>& rows) {
  std::string out =
      "seed,steps,longest_invalid_run,longest_still_run,longest_oscillation,rooms_unexplored,stuck,oscillating,"
      "room_entropy\n";
  char buf[64];
  for (const Behaviour& b : rows) {
    out += std::to_string(b.seed) + ',' + std::to_string(b.steps) + ',' + std::to_string(b.longest_invalid_run) + ',' +
           std::to_string(b.longest_still_run) + ',' + std::to_string(b.longest_oscillation) + ',' +
           std::to_string(b.rooms_unexplored()) + ',' + (IsStuck(b) ? "1" : "0") + ',' + (IsOscillating(b) ? "1" : "0") +
           ',';
    for (size_t k = 0; k < b.room_entropy.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%s%.4f", k ? ";" : "", b.room_entropy[k]);
      out += buf;
    }
    out += '\n';
  }
  WriteTextFile(path, out);
}

}  // namespace qs
