#include "common/rollout/rollout_batch.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace qs {

void RolloutBatch::Allocate(int64_t e, int64_t t, int64_t l, int64_t s, int64_t v, int64_t h, int64_t c) {
  envs = e;
  channels = c;
  steps = t;
  seq_len = l;
  image_size = s;
  action_vector_size = v;
  hidden = h;
  const size_t n = static_cast<size_t>(e * t);
  obs.assign(n * static_cast<size_t>(obs_size()), 0);
  action_vec.assign(n * static_cast<size_t>(v), 0.0f);
  episode_start.assign(n, 0);
  actions.assign(n, 0);
  logp.assign(n, 0.0f);
  values.assign(n, 0.0f);
  rewards.assign(n, 0.0f);
  terminated.assign(n, 0);
  truncated.assign(n, 0);
  truncation_value.assign(n, 0.0f);
  bootstrap_value.assign(static_cast<size_t>(e), 0.0f);
  seq_h.assign(static_cast<size_t>(num_sequences() * h), 0.0f);
  seq_c.assign(static_cast<size_t>(num_sequences() * h), 0.0f);
}

void RolloutBatch::RecordState(int64_t e, int64_t t, const float* h, const float* c) {
  if (t % seq_len != 0) return;
  const int64_t seq = e * sequences_per_env() + t / seq_len;
  std::copy(h, h + hidden, seq_h.data() + seq * hidden);
  std::copy(c, c + hidden, seq_c.data() + seq * hidden);
}

namespace {

// False, with the first non-finite value named in *detail, if v holds one.
bool AllFinite(const char* name, const std::vector<float>& v, std::string* detail) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      *detail = std::string(name) + "[" + std::to_string(i) + "] is not finite";
      return false;
    }
  }
  return true;
}

}  // namespace

const char* BatchProblemName(BatchProblem p) {
  switch (p) {
    case BatchProblem::kNone: return "none";
    case BatchProblem::kBadShape: return "bad_shape";
    case BatchProblem::kBadValue: return "bad_value";
    case BatchProblem::kNonFinite: return "non_finite";
  }
  return "unknown";
}

BatchProblem CheckRolloutBatch(const RolloutBatch& b, int64_t n_actions, std::string* detail) {
  auto fail = [&](BatchProblem p, std::string what) {
    *detail = std::move(what);
    return p;
  };
  if (b.envs <= 0 || b.steps <= 0 || b.seq_len <= 0) return fail(BatchProblem::kBadShape, "empty batch or sequence length");
  if (b.steps % b.seq_len != 0)
    return fail(BatchProblem::kBadShape,
                "steps " + std::to_string(b.steps) + " is not a multiple of seq_len " + std::to_string(b.seq_len));
  const size_t n = static_cast<size_t>(b.samples());
  struct Size {
    const char* name;
    size_t actual, expected;
  };
  const Size sizes[] = {
      {"obs", b.obs.size(), n * static_cast<size_t>(b.obs_size())},
      {"action_vec", b.action_vec.size(), n * static_cast<size_t>(b.action_vector_size)},
      {"episode_start", b.episode_start.size(), n},
      {"actions", b.actions.size(), n},
      {"logp", b.logp.size(), n},
      {"values", b.values.size(), n},
      {"rewards", b.rewards.size(), n},
      {"terminated", b.terminated.size(), n},
      {"truncated", b.truncated.size(), n},
      {"truncation_value", b.truncation_value.size(), n},
      {"bootstrap_value", b.bootstrap_value.size(), static_cast<size_t>(b.envs)},
      {"seq_h", b.seq_h.size(), static_cast<size_t>(b.num_sequences() * b.hidden)},
      {"seq_c", b.seq_c.size(), static_cast<size_t>(b.num_sequences() * b.hidden)},
  };
  for (const Size& s : sizes)
    if (s.actual != s.expected)
      return fail(BatchProblem::kBadShape, std::string(s.name) + " has " + std::to_string(s.actual) +
                                               " values, expected " + std::to_string(s.expected));
  for (size_t i = 0; i < n; ++i)
    if (b.actions[i] < 0 || b.actions[i] >= n_actions)
      return fail(BatchProblem::kBadValue, "actions[" + std::to_string(i) + "] = " + std::to_string(b.actions[i]) +
                                               " is outside [0, " + std::to_string(n_actions) + ")");
  for (const auto& [name, v] : {std::pair<const char*, const std::vector<float>*>{"action_vec", &b.action_vec},
                                {"logp", &b.logp},
                                {"values", &b.values},
                                {"rewards", &b.rewards},
                                {"truncation_value", &b.truncation_value},
                                {"bootstrap_value", &b.bootstrap_value},
                                {"seq_h", &b.seq_h},
                                {"seq_c", &b.seq_c}}) {
    if (!AllFinite(name, *v, detail)) return BatchProblem::kNonFinite;
  }
  detail->clear();
  return BatchProblem::kNone;
}

}  // namespace qs
