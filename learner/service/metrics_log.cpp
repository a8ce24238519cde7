#include "learner/service/metrics_log.h"

#include <sstream>

#include "common/error.h"
#include "common/json.h"

namespace qs {

std::string MetricsJson(const TrainingMetrics& m) {
  std::ostringstream os;
  os.precision(6);
  const auto& e = m.episodes();
  const auto& d = m.dropped();
  os << "{\"update\": " << m.update() << ", \"policy_version\": " << m.policy_version() << ", \"env_steps\": " << m.env_steps()
     << ", \"wall_time_s\": " << m.wall_time_s() << ", \"loss\": " << m.loss() << ", \"policy_loss\": " << m.policy_loss()
     << ", \"value_loss\": " << m.value_loss() << ", \"entropy\": " << m.entropy() << ", \"approx_kl\": " << m.approx_kl()
     << ", \"clip_fraction\": " << m.clip_fraction() << ", \"explained_variance\": " << m.explained_variance()
     << ", \"learning_rate\": " << m.learning_rate() << ", \"grad_norm\": " << m.grad_norm()
     << ", \"samples_per_s\": " << m.samples_per_s() << ", \"env_steps_per_s\": " << m.env_steps_per_s()
     << ", \"mean_policy_lag\": " << m.mean_policy_lag() << ", \"max_policy_lag\": " << m.max_policy_lag()
     << ", \"episodes\": " << e.episodes() << ", \"mean_return\": " << e.mean_return() << ", \"success_rate\": " << e.success_rate()
     << ", \"mean_final_entropy\": " << e.mean_final_entropy() << ", \"mean_invalid_actions\": " << e.mean_invalid_actions()
     << ", \"actors_alive\": " << m.actors_alive() << ", \"dropped\": {\"unparsable\": " << d.unparsable()
     << ", \"wrong_run\": " << d.wrong_run() << ", \"bad_shape\": " << d.bad_shape() << ", \"non_finite\": " << d.non_finite()
     << ", \"bad_value\": " << d.bad_value() << ", \"stale\": " << d.stale() << ", \"lost\": " << d.lost()
     << ", \"corrupt_payload\": " << d.corrupt_payload() << ", \"payload_size\": " << d.payload_size()
     << ", \"payload_claim\": " << d.payload_claim() << "}";
  const RejectedInput& x = m.rejected();
  os << ", \"rejected\": {\"episode_unparsable\": " << x.episode_unparsable() << ", \"episode_wrong_run\": "
     << x.episode_wrong_run() << ", \"episode_bad_value\": " << x.episode_bad_value() << ", \"status_unparsable\": "
     << x.status_unparsable() << ", \"status_wrong_run\": " << x.status_wrong_run() << "}";
  const RecordingStatus& r = m.recording();
  os << ", \"recording\": {\"enabled\": " << (r.enabled() ? "true" : "false") << ", \"active\": "
     << (r.active() ? "true" : "false") << ", \"chunks\": " << r.chunks() << ", \"episodes\": " << r.episodes()
     << ", \"bytes\": " << r.bytes() << ", \"files_finished\": " << r.files_finished()
     << ", \"files_removed\": " << r.files_removed() << ", \"bytes_removed\": " << r.bytes_removed()
     << ", \"error\": " << JsonQuote(r.error()) << "}}";
  return os.str();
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
  jsonl_ << MetricsJson(m) << "\n";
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
                                 {"actors/mean_policy_lag", m.mean_policy_lag()}});
}

}  // namespace qs
