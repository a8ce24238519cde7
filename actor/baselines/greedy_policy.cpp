#include "actor/baselines/greedy_policy.h"

namespace qs {

int GreedyChoose(const std::array<SearchEnv::Preview, kNumActions>& previews) {
  int best = -1;
  for (int a : kGreedyPreference) {
    if (previews[a].invalid) continue;
    // Strictly greater: an equal gain keeps the earlier action of the preference order.
    if (best < 0 || previews[a].mutual_information > previews[best].mutual_information) best = a;
  }
  return best < 0 ? kNothing : best;
}

GreedyDecision GreedyDecide(SearchEnv& env) {
  GreedyDecision d;
  for (int a = 0; a < kNumActions; ++a) d.previews[a] = env.PreviewAction(a);
  d.action = GreedyChoose(d.previews);
  d.gain = d.previews[d.action].mutual_information;
  return d;
}

}  // namespace qs
