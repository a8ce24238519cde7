// qs-eval's files (docs/evaluation.md): per-episode CSV, summary JSON, curves CSV, markdown
// tables, and the output folder that appears only when complete.
//
// episodes.csv  one row per episode, seed order:
//   seed,success,success_step,h_mu_t<mid>,h_mu_t<T>,invalid_actions,return,return_full,h_0,...,h_<T>
//   success_step is -1 without success; h_t is H_mu after step t (h_0 after the first observation).
// curves.csv    step,mean,p5,p95,success_rate (Fig. 5.3's curves; what the gnuplot scripts plot)
// summary.json  the EvalSummary scalars and the run's identity (method, scenario, seeds, budget)
#pragma once

#include <string>
#include <vector>

#include "actor/eval/episode_record.h"

namespace qs {

// Writers: IoError naming the path if it cannot be written.
void WriteEpisodesCsv(const std::string& path, const std::vector<EpisodeRecord>& records);
void WriteCurvesCsv(const std::string& path, const EvalSummary& summary);
void WriteSummaryJson(const std::string& path, const EvalSummary& summary, const std::string& extra_json_fields = "");

// IoError naming the file (and line) if it cannot be read, has another layout (header), a
// malformed or truncated row, or rows of different budgets. A path ending in .gz is read through
// zlib: shipped policy folders keep their episodes gzipped (docs/evaluation.md), a quarter of the
// size; a damaged or truncated gzip stream is an IoError too.
std::vector<EpisodeRecord> ReadEpisodesCsv(const std::string& path);

// dir/episodes.csv, or dir/episodes.csv.gz where only that is there (IoError naming both if
// neither is).
std::string EpisodesCsvIn(const std::string& dir);

struct SummaryIdentity {
  std::string method, scenario;
  double beta = 0.05;
};
// The identity fields of a summary.json; IoError if unreadable or missing them.
SummaryIdentity ReadSummaryIdentity(const std::string& path);

// Table 5.1's layout (plus invalid actions, as Table 5.2): one row per summary, grouped by
// scenario in the order given.
//   | Scenario | Method | Success t=256 | Success t=512 | Steps to success | Residual entropy | Invalid actions |
std::string FormatTable(const std::vector<EvalSummary>& rows);

// "mean ± std" with the given decimals; "—" for no values.
std::string FormatMeanStd(const MeanStd& m, int decimals);

// An output folder written under a temporary sibling name and renamed into place by Commit(), so
// a folder with the final name is always complete. The constructor creates the temporary folder
// (IoError naming the parent if it cannot: missing permissions, a file in the way); the
// destructor removes it unless committed. Commit replaces an existing folder of the final name.
class StagedDir {
 public:
  explicit StagedDir(const std::string& final_path);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;
  const std::string& path() const { return tmp_; }      // write here
  const std::string& final_path() const { return final_; }
  void Commit();

 private:
  std::string final_, tmp_;
  bool committed_ = false;
};

// Writes text to path (IoError naming it on failure).
void WriteTextFile(const std::string& path, const std::string& text);
std::string ReadTextFile(const std::string& path);  // IoError if unreadable

}  // namespace qs
