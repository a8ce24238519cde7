#include "learner/service/side_input.h"

#include <cmath>

namespace qs {

bool SideInputFilter::Episode(const EpisodeSummary& s) {
  if (s.run_id() != run_id_) {
    ++episode_wrong_run_;
    return false;
  }
  // success_step is -1 when the target was never found; every other count is >= 0.
  if (!std::isfinite(s.episode_return()) || !std::isfinite(s.final_entropy()) || s.steps() < 0 ||
      s.invalid_actions() < 0 || s.success_step() < -1) {
    ++episode_bad_value_;
    return false;
  }
  return true;
}

bool SideInputFilter::Status(const Heartbeat& h) {
  if (h.run_id() != run_id_) {
    ++status_wrong_run_;
    return false;
  }
  return true;
}

void SideInputFilter::Fill(const ReaderCounters& episode_reader, const ReaderCounters& status_reader,
                           RejectedInput* out) const {
  out->set_episode_unparsable(episode_reader.malformed());
  out->set_episode_wrong_run(episode_wrong_run_);
  out->set_episode_bad_value(episode_bad_value_);
  out->set_status_unparsable(status_reader.malformed());
  out->set_status_wrong_run(status_wrong_run_);
}

}  // namespace qs
