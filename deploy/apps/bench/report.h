// qs-bench output: one JSON object per line (docs/design.md §6), and the statistics used for it.
//
//   {"bench": "env", "metric": "step_per_s_per_core", "value": 2100.5, "unit": "steps/s",
//    "baseline": "render_frames_per_s_per_core", "ratio": 0.91, "reps": 5}
//
// Machines are shared and noisy: every timed figure is the median of several repetitions, and a
// comparison is a ratio against a baseline measured in the same run.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace qs::bench {

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Line {
  std::string bench, metric, unit;
  double value = 0;
  std::string baseline;  // metric name of the baseline, empty if none
  double ratio = 0;      // value / baseline value, when baseline is set
  int reps = 0;          // repetitions the median was taken over (0: not a timing)
  std::string extra;     // additional JSON members, e.g. "\"scenario\": \"multi-room\""
};

inline std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

inline void Print(const Line& l) {
  std::printf("{\"bench\": \"%s\", \"metric\": \"%s\", \"value\": %.6g, \"unit\": \"%s\"", Escape(l.bench).c_str(),
              Escape(l.metric).c_str(), l.value, Escape(l.unit).c_str());
  if (!l.baseline.empty()) std::printf(", \"baseline\": \"%s\", \"ratio\": %.4f", Escape(l.baseline).c_str(), l.ratio);
  if (l.reps > 0) std::printf(", \"reps\": %d", l.reps);
  if (!l.extra.empty()) std::printf(", %s", l.extra.c_str());
  std::printf("}\n");
  std::fflush(stdout);
}

}  // namespace qs::bench
