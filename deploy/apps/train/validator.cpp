#include "deploy/apps/train/validator.h"

#include <google/protobuf/util/json_util.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "actor/eval/episode_record.h"
#include "actor/eval/results_io.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "common/nn/weights_io.h"
#include "common/process.h"
#include "learner/checkpoint_store.h"
#include "learner/service/run_folder.h"
#include "learner/service/validation_results.h"

namespace qs {
namespace fs = std::filesystem;

namespace {

std::string ToJson(const ValidationResult& r) {
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  o.add_whitespace = true;
  std::string s;
  (void)google::protobuf::util::MessageToJsonString(r, &s, o);  // cannot fail for a plain message
  return s;
}

// The best so far of a resumed run, from its best/validation.json; none if there is none.
std::optional<ValidationResult> ReadBest(const RunFolder& folder) {
  const std::string path = folder.best() + "/validation.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  ValidationResult r;
  if (!google::protobuf::util::JsonStringToMessage(ReadTextFile(path), &r).ok())
    throw IoError(path + ": not a ValidationResult (remove the best/ folder to start it again)");
  return r;
}

}  // namespace

void ValidateValidationOptions(const ValidationOptions& o, int checkpoint_every, const RunConfig& cfg) {
  if (o.every == 0) return;
  RequireRange("--eval-every", o.every, 1, 1000000);
  if (o.every % checkpoint_every != 0)
    throw ConfigError("--eval-every " + std::to_string(o.every) + ": must be a multiple of --checkpoint-every " +
                      std::to_string(checkpoint_every) + " (only saved checkpoints can be evaluated)");
  RequireRange("--eval-episodes", o.episodes, 1, static_cast<int>(cfg.seeds().validation_range()));
  if (access((o.bin_dir + "/qs-eval").c_str(), X_OK) != 0)
    throw IoError("--eval-every: cannot find " + o.bin_dir + "/qs-eval (build it: cmake --build --preset release)");
}

bool BetterValidation(const ValidationResult& a, const std::optional<ValidationResult>& b) {
  if (!b) return true;
  if (a.success_256() != b->success_256()) return a.success_256() > b->success_256();
  if (a.success_512() != b->success_512()) return a.success_512() > b->success_512();
  // Fewer steps is better; no success at all (NaN steps) is never better.
  if (std::isnan(a.mean_steps_to_success())) return false;
  return std::isnan(b->mean_steps_to_success()) || a.mean_steps_to_success() < b->mean_steps_to_success();
}

Validator::Validator(ValidationOptions o, RunConfig cfg, std::string run_dir)
    : o_(std::move(o)), cfg_(std::move(cfg)), run_dir_(std::move(run_dir)) {
  if (enabled()) best_ = ReadBest(RunFolder{run_dir_});
}

Validator::~Validator() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

std::string Validator::EvalDir(uint64_t version) const {
  char name[32];
  std::snprintf(name, sizeof name, "/v%012llu", static_cast<unsigned long long>(version));
  return RunFolder{run_dir_}.validation() + name;
}

void Validator::OnUpdate(const TrainingMetrics& m) {
  if (!enabled() || m.update() == 0 || m.update() % static_cast<uint64_t>(o_.every) != 0) return;
  if (pending_) std::fprintf(stderr, "\nqs-train: validation of v%lu skipped: v%lu is due and one is still running\n",
                             static_cast<unsigned long>(pending_->version), static_cast<unsigned long>(m.policy_version()));
  pending_ = Due{m.policy_version(), m.env_steps(), m.wall_time_s()};
}

bool Validator::Start(const Due& d) {
  const std::string ckpt = RunFolder{run_dir_}.checkpoints() + "/" + CheckpointStore::FileName(d.version);
  std::error_code ec;
  if (!fs::exists(ckpt, ec)) return false;
  const std::string dir = EvalDir(d.version);
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create " + dir + ": " + ec.message());
  nn::SaveWeightsFile(dir + "/weights.pb", ReadCheckpointFile(ckpt).weights());
  std::vector<std::string> argv = {o_.bin_dir + "/qs-eval", "--policy", dir + "/weights.pb", "--config",
                                   RunFolder{run_dir_}.config(), "--seed-base",
                                   std::to_string(cfg_.seeds().validation_base()), "--episodes",
                                   std::to_string(o_.episodes), "--threads", "1", "--nice", "19", "--media", "0",
                                   "--no-plots", "--name", "validation", "--out", dir};
  if (!o_.sample) argv.push_back("--argmax");
  pid_ = SpawnLogged(argv, dir + "/qs-eval.log");
  running_ = d;
  return true;
}

void Validator::Collect(int status) {
  const Due d = *running_;
  running_.reset();
  pid_ = -1;
  const std::string dir = EvalDir(d.version);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "\nqs-train: validation of v%lu failed; see %s/qs-eval.log\n",
                 static_cast<unsigned long>(d.version), dir.c_str());
    return;
  }
  std::string episodes;  // qs-eval's one result folder, <dir>/validation-<scenario>/
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "episodes.csv")) episodes = (e.path() / "episodes.csv").string();
  }
  if (episodes.empty()) throw IoError(dir + ": qs-eval exited 0 but wrote no episodes.csv");
  const EvalSummary s = Summarize("validation", "", cfg_.env().success_entropy(), ReadEpisodesCsv(episodes));
  ValidationResult r;
  r.set_policy_version(d.version);
  r.set_env_steps(d.env_steps);
  r.set_wall_time_s(d.wall_time_s);
  r.set_episodes(static_cast<uint32_t>(s.episodes));
  r.set_seed_base(cfg_.seeds().validation_base());
  r.set_mode(o_.sample ? "sampled" : "argmax");
  r.set_success_256(static_cast<float>(s.success_mid));
  r.set_success_512(static_cast<float>(s.success_end));
  r.set_mean_steps_to_success(static_cast<float>(s.steps_to_success.mean));
  r.set_mean_final_entropy(static_cast<float>(s.residual_entropy.mean));
  r.set_mean_invalid_actions(static_cast<float>(s.invalid_actions.mean));
  r.set_best(BetterValidation(r, best_));
  if (r.best()) {
    // A model folder, replaced whole: written beside it, then renamed over it.
    const RunFolder folder{run_dir_};
    const std::string tmp = folder.best() + ".tmp";
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    fs::copy_file(dir + "/weights.pb", tmp + "/weights.pb");
    fs::copy_file(folder.config(), tmp + "/config.pbtxt");
    WriteTextFile(tmp + "/validation.json", ToJson(r));
    fs::remove_all(folder.best());
    fs::rename(tmp, folder.best());
    best_ = r;
  }
  fs::remove(dir + "/weights.pb");  // 20 MB each; the best one is in best/
  WriteValidationResult(RunFolder{run_dir_}.validation(), r);
  std::fprintf(stderr, "\nqs-train: validation v%lu (%ld env steps, %u episodes, %s): success %.2f / %.2f, %.1f steps%s\n",
               static_cast<unsigned long>(d.version), static_cast<long>(d.env_steps), r.episodes(), r.mode().c_str(),
               r.success_256(), r.success_512(), r.mean_steps_to_success(), r.best() ? "  (best so far: best/)" : "");
}

void Validator::Poll() {
  if (!enabled()) return;
  if (pid_ > 0) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return;
    Collect(status);
  }
  if (pending_ && Start(*pending_)) pending_.reset();
}

void Validator::Finish() {
  if (!enabled()) return;
  for (;;) {
    if (pid_ > 0) {
      int status = 0;
      waitpid(pid_, &status, 0);
      Collect(status);
    }
    if (!pending_ || !Start(*pending_)) break;
    pending_.reset();
  }
}

}  // namespace qs
