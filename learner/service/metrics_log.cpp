#include "learner/service/metrics_log.h"

#include <google/protobuf/util/json_util.h>

#include "common/error.h"

namespace qs {

namespace {

// What every line has, so that a reader never meets a missing object.
TrainingMetrics Complete(const TrainingMetrics& m) {
  TrainingMetrics out = m;
  out.mutable_dropped();
  out.mutable_episodes();
  out.mutable_rejected();
  out.mutable_recording();
  return out;
}

}  // namespace

std::string ToMetricsLine(const TrainingMetrics& m) {
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  std::string line;
  const auto status = google::protobuf::util::MessageToJsonString(Complete(m), &line, o);
  if (!status.ok()) throw IoError("cannot print metrics as JSON: " + status.ToString());
  return line;
}

TrainingMetrics ParseMetricsLine(const std::string& line, const std::string& where) {
  TrainingMetrics m;
  const auto status = google::protobuf::util::JsonStringToMessage(line, &m);
  if (!status.ok()) throw IoError(where + ": not a TrainingMetrics JSON line: " + std::string(status.message()));
  return m;
}

std::vector<TrainingMetrics> ReadMetricsFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::vector<TrainingMetrics> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!line.empty()) out.push_back(ParseMetricsLine(line, path + ":" + std::to_string(n)));
  }
  return out;
}

void FillUpdateStats(const UpdateStats& s, TrainingMetrics* m) {
  m->set_policy_version(s.version);
  m->set_env_steps(s.env_steps);
  m->set_loss(static_cast<float>(s.loss));
  m->set_policy_loss(static_cast<float>(s.policy_loss));
  m->set_value_loss(static_cast<float>(s.value_loss));
  m->set_entropy(static_cast<float>(s.entropy));
  m->set_approx_kl(static_cast<float>(s.approx_kl));
  m->set_clip_fraction(static_cast<float>(s.clip_fraction));
  m->set_explained_variance(static_cast<float>(s.explained_variance));
  m->set_learning_rate(static_cast<float>(s.learning_rate));
  m->set_grad_norm(static_cast<float>(s.grad_norm));
  m->set_reward_scale(static_cast<float>(s.reward_scale));
  if (s.return_stats) *m->mutable_return_stats() = *s.return_stats;
  m->set_samples_per_s(static_cast<float>(s.samples_per_s));
}

void EpisodeWindow::Add(double episode_return, bool success, double final_entropy, int invalid_actions, int steps) {
  ++n_;
  ret_ += episode_return;
  success_ += success;
  entropy_ += final_entropy;
  invalid_ += invalid_actions;
  steps_ += steps;
}

void EpisodeWindow::Add(const EpisodeSummary& s) {
  Add(s.episode_return(), s.success(), s.final_entropy(), s.invalid_actions(), s.steps());
}

void EpisodeWindow::Fill(EpisodeStats* out) const {
  out->set_episodes(n_);
  if (n_ == 0) return;
  out->set_mean_return(static_cast<float>(ret_ / n_));
  out->set_success_rate(static_cast<float>(success_ / n_));
  out->set_mean_final_entropy(static_cast<float>(entropy_ / n_));
  out->set_mean_invalid_actions(static_cast<float>(invalid_ / n_));
  out->set_mean_steps(static_cast<float>(steps_ / n_));
}

MetricsLog::MetricsLog(const RunFolder& folder, std::optional<int64_t> resumed_at_steps)
    : path_(folder.metrics()), jsonl_(path_, std::ios::app), tb_(folder.tensorboard()) {
  if (!jsonl_) throw IoError("cannot write " + path_);
  if (resumed_at_steps) tb_.AddSessionStart(*resumed_at_steps);
}

void MetricsLog::Write(const TrainingMetrics& m) {
  jsonl_ << ToMetricsLine(m) << "\n";
  jsonl_.flush();
  if (!jsonl_) throw IoError("cannot write " + path_);
  const EpisodeStats& e = m.episodes();
  tb_.AddScalars(m.env_steps(), {{"loss/policy", m.policy_loss()},
                                 {"loss/value", m.value_loss()},
                                 {"loss/entropy", m.entropy()},
                                 {"ppo/approx_kl", m.approx_kl()},
                                 {"ppo/clip_fraction", m.clip_fraction()},
                                 {"ppo/explained_variance", m.explained_variance()},
                                 {"ppo/learning_rate", m.learning_rate()},
                                 {"ppo/grad_norm", m.grad_norm()},
                                 {"speed/env_steps_per_s", m.env_steps_per_s()},
                                 {"speed/samples_per_s", m.samples_per_s()},
                                 {"episode/return", e.mean_return()},
                                 {"episode/success_rate", e.success_rate()},
                                 {"episode/final_entropy", e.mean_final_entropy()},
                                 {"episode/invalid_actions", e.mean_invalid_actions()},
                                 {"actors/alive", static_cast<float>(m.actors_alive())},
                                 {"actors/mean_policy_lag", m.mean_policy_lag()},
                                 {"ppo/reward_scale", m.reward_scale()}});
  if (m.has_validation()) {
    const ValidationResult& v = m.validation();
    tb_.AddScalars(v.env_steps(), {{"validation/success_256", v.success_256()},
                                   {"validation/success_512", v.success_512()},
                                   {"validation/steps_to_success", v.mean_steps_to_success()},
                                   {"validation/final_entropy", v.mean_final_entropy()},
                                   {"validation/invalid_actions", v.mean_invalid_actions()}});
  }
}

}  // namespace qs
