#include "learner/checkpoint_store.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unordered_set>

#include "common/config/text_config.h"
#include "common/error.h"
#include "common/io/crc32c.h"
#include "common/io/posix_file.h"
#include "common/nn/weights_io.h"

namespace qs {
namespace {

namespace fs = std::filesystem;

// Field 15, wire type 5 (fixed32): the one-byte tag of file_crc32c.
constexpr char kCrcTag = static_cast<char>((15 << 3) | 5);
constexpr size_t kTrailerSize = 5;
// Larger files are refused before they are read (the thesis network's checkpoint is ~46 MB).
constexpr uint64_t kMaxCheckpointBytes = 1ull << 30;

constexpr std::string_view kPrefix = "ckpt-";
constexpr std::string_view kSuffix = ".pb";

// The version in a checkpoint file name, or nullopt for any other name.
std::optional<uint64_t> VersionOf(const std::string& name) {
  if (name.size() <= kPrefix.size() + kSuffix.size() || !name.starts_with(kPrefix) || !name.ends_with(kSuffix))
    return std::nullopt;
  const char* b = name.data() + kPrefix.size();
  const char* e = name.data() + name.size() - kSuffix.size();
  uint64_t v = 0;
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e) return std::nullopt;
  return v;
}

// False, with the problem in *detail, unless r is a usable xoshiro256** state.
bool RngUsable(const RngState& r, const char* what, std::string* detail) {
  if (r.s_size() != 4) *detail = std::string(what) + " has " + std::to_string(r.s_size()) + " words, not 4";
  else if (r.s(0) == 0 && r.s(1) == 0 && r.s(2) == 0 && r.s(3) == 0) *detail = std::string(what) + " is all zero";
  else return true;
  return false;
}

// False, with the problem in *detail, unless m holds n finite moments (>= 0 if non_negative).
template <typename Values>
bool MomentsUsable(const Values& m, int64_t n, const char* what, bool non_negative, std::string* detail) {
  if (m.size() != n) {
    *detail = std::string("adam.") + what + " has " + std::to_string(m.size()) + " values, the weights " + std::to_string(n);
    return false;
  }
  for (int64_t i = 0; i < n; ++i) {
    const float x = m.Get(static_cast<int>(i));
    if (!std::isfinite(x) || (non_negative && x < 0)) {
      *detail = std::string("adam.") + what + " value " + std::to_string(i) + " is " + std::to_string(x);
      return false;
    }
  }
  return true;
}

// The layout the weights message describes in *out, or false with the problem in *detail. Checks
// what ParamLayout::Add would assert on (unique names) and what could overflow (negative or huge
// dimensions).
bool RebuildLayout(const PolicyWeights& w, nn::ParamLayout* out, std::string* detail) {
  std::unordered_set<std::string> names;
  const int64_t limit = w.parameters_size();
  for (int i = 0; i < w.layout_size(); ++i) {
    const TensorLayout& t = w.layout(i);
    if (!names.insert(t.name()).second) {
      *detail = "weights tensor name " + t.name() + " appears twice";
      return false;
    }
    int64_t numel = 1;
    for (int64_t d : t.shape()) {
      if (d < 0 || (d > 0 && numel > limit / d)) {
        *detail = "weights tensor " + t.name() + " has an impossible shape";
        return false;
      }
      numel *= d;
    }
    out->Add(t.name(), nn::Shape(t.shape().begin(), t.shape().end()));
  }
  return true;
}

}  // namespace

Checkpoint MakeCheckpoint(const PpoUpdater& updater, const RunConfig& run, const LearnerState& learner) {
  Checkpoint c;
  *c.mutable_weights() = nn::ToWeightsProto(updater.net(), updater.version());
  AdamState* a = c.mutable_adam();
  const Adam& adam = updater.optimizer();
  a->set_step(adam.step());
  a->mutable_m()->Add(adam.m().begin(), adam.m().end());
  a->mutable_v()->Add(adam.v().begin(), adam.v().end());
  c.set_policy_version(updater.version());
  c.set_env_steps(updater.env_steps());
  c.set_update_count(learner.update_count);
  uint64_t s[4];
  updater.rng().GetState(s);
  c.mutable_updater_rng()->mutable_s()->Add(s, s + 4);
  if (learner.rng) c.mutable_learner_rng()->mutable_s()->Add(learner.rng->begin(), learner.rng->end());
  if (run.ppo().normalize_reward()) *c.mutable_return_stats() = updater.return_scale().ToProto();
  *c.mutable_run() = run;
  c.set_wall_time(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count());
  return c;
}

const char* CheckpointProblemName(CheckpointProblem p) {
  switch (p) {
    case CheckpointProblem::kNone: return "none";
    case CheckpointProblem::kWeights: return "weights";
    case CheckpointProblem::kOptimizer: return "optimizer";
    case CheckpointProblem::kCounters: return "counters";
    case CheckpointProblem::kRandomState: return "random_state";
    case CheckpointProblem::kReturnStats: return "return_stats";
    case CheckpointProblem::kRunConfig: return "run_config";
  }
  return "unknown";
}

CheckpointProblem CheckCheckpoint(const Checkpoint& ckpt, const nn::ParamLayout* expected, std::string* detail) {
  using P = CheckpointProblem;
  auto fail = [&](P p, std::string what) {
    *detail = std::move(what);
    return p;
  };
  if (!ckpt.has_weights()) return fail(P::kWeights, "no weights");
  const PolicyWeights& w = ckpt.weights();
  std::vector<float> scratch(static_cast<size_t>(w.parameters_size()));
  try {
    if (expected) {
      scratch.resize(static_cast<size_t>(expected->size()));
      nn::LoadWeightsProto(w, *expected, scratch.data());
    } else {
      nn::ParamLayout own;
      if (!RebuildLayout(w, &own, detail)) return P::kWeights;
      nn::LoadWeightsProto(w, own, scratch.data());
    }
  } catch (const nn::LayoutError& e) {
    return fail(P::kWeights, e.what());
  }
  const int64_t n = w.parameters_size();
  if (!ckpt.has_adam()) return fail(P::kOptimizer, "no Adam state");
  if (ckpt.adam().step() < 0) return fail(P::kOptimizer, "adam.step is negative");
  if (!MomentsUsable(ckpt.adam().m(), n, "m", false, detail)) return P::kOptimizer;
  if (!MomentsUsable(ckpt.adam().v(), n, "v", true, detail)) return P::kOptimizer;
  if (ckpt.policy_version() != w.version())
    return fail(P::kCounters, "policy_version " + std::to_string(ckpt.policy_version()) +
                                  " differs from the weights' version " + std::to_string(w.version()));
  if (ckpt.env_steps() < 0) return fail(P::kCounters, "env_steps is negative");
  if (ckpt.update_count() < 0) return fail(P::kCounters, "update_count is negative");
  if (!ckpt.has_updater_rng()) return fail(P::kRandomState, "no updater_rng");
  if (!RngUsable(ckpt.updater_rng(), "updater_rng", detail)) return P::kRandomState;
  if (ckpt.has_learner_rng() && !RngUsable(ckpt.learner_rng(), "learner_rng", detail)) return P::kRandomState;
  if (ckpt.has_return_stats())
    if (const std::string why = ReturnScale::Problem(ckpt.return_stats()); !why.empty()) return fail(P::kReturnStats, why);
  if (!ckpt.has_run()) return fail(P::kRunConfig, "no run config");
  detail->clear();
  return P::kNone;
}

LearnerState Restore(const Checkpoint& ckpt, PpoUpdater* updater) {
  nn::PolicyNet& net = updater->net();
  if (std::string err; CheckCheckpoint(ckpt, &net.layout(), &err) != CheckpointProblem::kNone)
    throw nn::LayoutError("checkpoint does not fit this learner: " + err);
  Adam& adam = updater->optimizer();
  if (adam.size() != net.num_params())
    throw nn::LayoutError("the optimiser holds " + std::to_string(adam.size()) + " moments for " +
                          std::to_string(net.num_params()) + " parameters");
  // Everything is checked: from here on nothing throws.
  nn::LoadWeightsProto(ckpt.weights(), &net);
  std::copy(ckpt.adam().m().begin(), ckpt.adam().m().end(), adam.m().begin());
  std::copy(ckpt.adam().v().begin(), ckpt.adam().v().end(), adam.v().begin());
  adam.set_step(ckpt.adam().step());
  uint64_t s[4];
  std::copy(ckpt.updater_rng().s().begin(), ckpt.updater_rng().s().end(), s);
  updater->rng().SetState(s);
  // A checkpoint without them (a run that did not normalise rewards) starts the statistics afresh.
  updater->return_scale().FromProto(ckpt.has_return_stats() ? ckpt.return_stats() : ReturnStats());
  updater->Restore(ckpt.policy_version(), ckpt.env_steps());
  LearnerState out;
  out.update_count = ckpt.update_count();
  if (ckpt.has_learner_rng()) {
    std::array<uint64_t, 4> r;
    std::copy(ckpt.learner_rng().s().begin(), ckpt.learner_rng().s().end(), r.begin());
    out.rng = r;
  }
  return out;
}

std::string EncodeCheckpointFile(const Checkpoint& ckpt) {
  std::string bytes;
  if (ckpt.has_file_crc32c()) {
    Checkpoint copy = ckpt;
    copy.clear_file_crc32c();
    copy.SerializeToString(&bytes);
  } else {
    ckpt.SerializeToString(&bytes);
  }
  const uint32_t crc = crc32c::Mask(crc32c::Value(bytes.data(), bytes.size()));
  bytes.push_back(kCrcTag);
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((crc >> (8 * i)) & 0xff));
  return bytes;
}

Checkpoint DecodeCheckpointFile(std::string_view bytes, const std::string& name, const nn::ParamLayout* expected) {
  if (bytes.size() < kTrailerSize || bytes[bytes.size() - kTrailerSize] != kCrcTag)
    throw IoError(name + ": not a checkpoint, or truncated (no checksum at its end)");
  const std::string_view body = bytes.substr(0, bytes.size() - kTrailerSize);
  uint32_t stored = 0;
  for (int i = 3; i >= 0; --i) stored = (stored << 8) | static_cast<uint8_t>(bytes[bytes.size() - 4 + i]);
  if (crc32c::Mask(crc32c::Value(body.data(), body.size())) != stored)
    throw IoError(name + ": checksum mismatch (the file is damaged or truncated)");
  Checkpoint ckpt;
  if (!ckpt.ParseFromArray(body.data(), static_cast<int>(body.size())))
    throw IoError(name + ": does not parse as qs.Checkpoint");
  if (std::string err; CheckCheckpoint(ckpt, expected, &err) != CheckpointProblem::kNone) throw IoError(name + ": " + err);
  return ckpt;
}

Checkpoint ReadCheckpointFile(const std::string& path, const nn::ParamLayout* expected) {
  return DecodeCheckpointFile(io::ReadFileToString(path, kMaxCheckpointBytes), path, expected);
}

CheckpointStore::CheckpointStore(std::string dir, int keep_last) : dir_(std::move(dir)), keep_last_(keep_last) {
  RequireRange("checkpoint keep_last", keep_last, 1, 1000000);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw IoError("cannot create folder " + dir_ + ": " + ec.message());
}

std::string CheckpointStore::FileName(uint64_t version) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "ckpt-%012llu.pb", static_cast<unsigned long long>(version));
  return buf;
}

std::string CheckpointStore::Save(const PpoUpdater& updater, const RunConfig& run, const LearnerState& learner) {
  return Save(MakeCheckpoint(updater, run, learner));
}

std::string CheckpointStore::Save(const Checkpoint& ckpt) {
  const std::string path = (fs::path(dir_) / FileName(ckpt.policy_version())).string();
  io::WriteFileAtomically(path, EncodeCheckpointFile(ckpt));
  Prune(ckpt.policy_version());
  return path;
}

std::vector<std::string> CheckpointStore::List() const {
  std::vector<std::pair<uint64_t, std::string>> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (const auto v = VersionOf(name)) found.emplace_back(*v, it->path().string());
  }
  if (ec) throw IoError("cannot list " + dir_ + ": " + ec.message());
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (auto& [v, p] : found) out.push_back(std::move(p));
  return out;
}

void CheckpointStore::Prune(uint64_t saved_version) const {
  // Pruning is housekeeping: the checkpoint is already safe, so a failure here warns and returns.
  try {
    int kept = 0;
    bool removed = false;
    for (const std::string& path : List()) {
      const uint64_t v = *VersionOf(fs::path(path).filename().string());
      if (v >= saved_version) {
        if (v == saved_version) ++kept;
        continue;
      }
      if (kept < keep_last_) {
        ++kept;
        continue;
      }
      if (::unlink(path.c_str()) != 0) spdlog::warn("cannot remove old checkpoint {}", path);
      removed = true;
    }
    // Temporaries of saves that crashed before their rename.
    std::error_code ec;
    for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.ends_with(".tmp") && VersionOf(name.substr(0, name.size() - 4))) {
        if (::unlink(it->path().c_str()) != 0) spdlog::warn("cannot remove {}", it->path().string());
        removed = true;
      }
    }
    if (removed) io::SyncDir(dir_);
  } catch (const IoError& e) {
    spdlog::warn("pruning checkpoints in {}: {}", dir_, e.what());
  }
}

std::optional<CheckpointStore::Loaded> CheckpointStore::LoadLatest(const nn::ParamLayout* expected,
                                                                   std::vector<std::string>* skipped) const {
  for (const std::string& path : List()) {
    try {
      return Loaded{path, ReadCheckpointFile(path, expected)};
    } catch (const IoError& e) {
      spdlog::warn("skipping checkpoint {}", e.what());
      if (skipped) skipped->push_back(e.what());
    }
  }
  return std::nullopt;
}

}  // namespace qs
