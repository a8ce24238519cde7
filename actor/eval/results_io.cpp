#include "actor/eval/results_io.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/json.h"

namespace qs {
namespace fs = std::filesystem;
namespace {

std::string JsonMeanStd(const MeanStd& m) {
  return "{\"mean\": " + JsonNumber(m.mean) + ", \"std\": " + JsonNumber(m.std) + ", \"n\": " + std::to_string(m.n) + "}";
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double ParseDouble(const std::string& s, const std::string& where) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) throw IoError(where + ": '" + s + "' is not a number");
  return v;
}

long long ParseInt(const std::string& s, const std::string& where) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) throw IoError(where + ": '" + s + "' is not an integer");
  return v;
}

}  // namespace

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw IoError("cannot write " + path);
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError("cannot read " + path);
  return ss.str();
}

void WriteEpisodesCsv(const std::string& path, const std::vector<EpisodeRecord>& records) {
  const int budget = records.empty() ? 0 : records.front().budget(), mid = budget / 2;
  std::string s = "seed,success,success_step,h_mu_t" + std::to_string(mid) + ",h_mu_t" + std::to_string(budget) +
                  ",invalid_actions,return,return_full";
  for (int t = 0; t <= budget; ++t) s += ",h_" + std::to_string(t);
  s += '\n';
  for (const EpisodeRecord& r : records) {
    s += std::to_string(r.seed) + ',' + (r.success() ? "1" : "0") + ',' + std::to_string(r.success_step) + ',' +
         JsonNumber(r.EntropyAt(mid)) + ',' + JsonNumber(r.EntropyAt(budget)) + ',' + std::to_string(r.invalid_actions) + ',' +
         JsonNumber(r.ret, "%.17g") + ',' + JsonNumber(r.ret_full, "%.17g");
    for (float h : r.h_mu) s += ',' + JsonNumber(h);
    s += '\n';
  }
  WriteTextFile(path, s);
}

namespace {

// The whole of a gzip file, decompressed; IoError naming it if it is missing, not gzip, damaged
// or cut short (gzclose_r reports a stream that ended early).
std::string ReadGzipFile(const std::string& path) {
  gzFile gz = gzopen(path.c_str(), "rb");
  if (gz == nullptr) throw IoError("cannot read " + path);
  const bool plain = gzdirect(gz) == 1;  // peeks at the header: 1 for a file that is not gzip
  std::string text;
  char buf[1 << 16];
  int n = 0;
  while (!plain && (n = gzread(gz, buf, sizeof buf)) > 0) text.append(buf, static_cast<size_t>(n));
  int code = Z_OK;
  const std::string why = n < 0 ? gzerror(gz, &code) : "";
  const int closed = gzclose_r(gz);
  if (plain) throw IoError(path + ": not a gzip file");
  if (n < 0 || closed != Z_OK) throw IoError(path + ": damaged or truncated gzip stream" + (why.empty() ? "" : " (" + why + ")"));
  return text;
}

}  // namespace

std::string EpisodesCsvIn(const std::string& dir) {
  const std::string plain = dir + "/episodes.csv";
  if (fs::exists(plain)) return plain;
  if (fs::exists(plain + ".gz")) return plain + ".gz";
  throw IoError("cannot read " + plain + " (nor " + plain + ".gz)");
}

std::vector<EpisodeRecord> ReadEpisodesCsv(const std::string& path) {
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  std::istringstream in(gz ? ReadGzipFile(path) : ReadTextFile(path));
  std::string line;
  if (!std::getline(in, line)) throw IoError(path + ": empty file, expected the episodes.csv header");
  const std::vector<std::string> header = SplitCsv(line);
  const char* fixed[] = {"seed", "success", "success_step", nullptr, nullptr, "invalid_actions", "return", "return_full"};
  constexpr int kFixed = 8;
  if (header.size() < kFixed + 2) throw IoError(path + ": not an episodes.csv (header has " + std::to_string(header.size()) + " columns)");
  const int budget = static_cast<int>(header.size()) - kFixed - 1;
  for (int c = 0; c < kFixed; ++c) {
    const std::string want = fixed[c] ? fixed[c] : "h_mu_t" + std::to_string(c == 3 ? budget / 2 : budget);
    if (header[c] != want) throw IoError(path + ": not an episodes.csv (column " + std::to_string(c + 1) + " is '" + header[c] + "', expected '" + want + "')");
  }
  for (int t = 0; t <= budget; ++t)
    if (header[kFixed + t] != "h_" + std::to_string(t)) throw IoError(path + ": not an episodes.csv (column " + std::to_string(kFixed + t + 1) + " is '" + header[kFixed + t] + "')");
  std::vector<EpisodeRecord> out;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = path + ":" + std::to_string(lineno);
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCsv(line);
    if (f.size() != header.size())
      throw IoError(where + ": " + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()) + " (truncated?)");
    EpisodeRecord r;
    r.seed = static_cast<uint64_t>(ParseInt(f[0], where));
    r.success_step = static_cast<int>(ParseInt(f[2], where));
    r.invalid_actions = static_cast<int>(ParseInt(f[5], where));
    r.ret = ParseDouble(f[6], where);
    r.ret_full = ParseDouble(f[7], where);
    for (int t = 0; t <= budget; ++t) r.h_mu.push_back(static_cast<float>(ParseDouble(f[kFixed + t], where)));
    if ((f[1] == "1") != r.success() || r.success_step < -1 || r.success_step > budget)
      throw IoError(where + ": success and success_step disagree");
    out.push_back(std::move(r));
  }
  if (out.empty()) throw IoError(path + ": no episodes");
  return out;
}

void WriteCurvesCsv(const std::string& path, const EvalSummary& s) {
  std::string out = "step,mean,p5,p95,success_rate\n";
  for (int t = 0; t <= s.budget; ++t)
    out += std::to_string(t) + ',' + JsonNumber(s.mean_h[t]) + ',' + JsonNumber(s.p5_h[t]) + ',' + JsonNumber(s.p95_h[t]) + ',' + JsonNumber(s.success_rate[t]) + '\n';
  WriteTextFile(path, out);
}

void WriteSummaryJson(const std::string& path, const EvalSummary& s, const std::string& extra) {
  std::string j = "{\n";
  j += "  \"method\": " + JsonQuote(s.method) + ",\n";
  j += "  \"scenario\": " + JsonQuote(s.scenario) + ",\n";
  j += "  \"episodes\": " + std::to_string(s.episodes) + ",\n";
  j += "  \"first_seed\": " + std::to_string(s.first_seed) + ",\n";
  j += "  \"budget\": " + std::to_string(s.budget) + ",\n";
  j += "  \"mid_step\": " + std::to_string(s.mid) + ",\n";
  j += "  \"beta\": " + JsonNumber(s.beta, "%.7g") + ",\n";
  j += "  \"success_rate_mid\": " + JsonNumber(s.success_mid) + ",\n";
  j += "  \"success_rate_end\": " + JsonNumber(s.success_end) + ",\n";
  j += "  \"successes\": " + std::to_string(s.successes) + ",\n";
  j += "  \"steps_to_success\": " + JsonMeanStd(s.steps_to_success) + ",\n";
  j += "  \"residual_entropy\": " + JsonMeanStd(s.residual_entropy) + ",\n";
  j += "  \"invalid_actions\": " + JsonMeanStd(s.invalid_actions) + ",\n";
  j += "  \"return\": " + JsonMeanStd(s.ret);
  if (!extra.empty()) j += ",\n" + extra;
  j += "\n}\n";
  WriteTextFile(path, j);
}

SummaryIdentity ReadSummaryIdentity(const std::string& path) {
  google::protobuf::Struct doc;
  const auto status = google::protobuf::util::JsonStringToMessage(ReadTextFile(path), &doc);
  if (!status.ok()) throw IoError(path + ": not JSON (" + std::string(status.message()) + ")");
  const auto& f = doc.fields();
  auto str = [&](const char* key) {
    const auto it = f.find(key);
    if (it == f.end() || !it->second.has_string_value()) throw IoError(path + ": missing \"" + std::string(key) + "\"");
    return it->second.string_value();
  };
  SummaryIdentity id;
  id.method = str("method");
  id.scenario = str("scenario");
  const auto it = f.find("beta");
  if (it == f.end() || !it->second.has_number_value()) throw IoError(path + ": missing \"beta\"");
  id.beta = it->second.number_value();
  return id;
}

std::string FormatMeanStd(const MeanStd& m, int decimals) {
  if (m.n == 0 || !std::isfinite(m.mean)) return "—";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, m.mean, decimals, m.std);
  return buf;
}

std::string FormatTable(const std::vector<EvalSummary>& rows) {
  if (rows.empty()) return "";
  const int mid = rows.front().mid, budget = rows.front().budget;
  std::string s = "| Scenario | Method | Success t=" + std::to_string(mid) + " | Success t=" + std::to_string(budget) +
                  " | Steps to success | Residual entropy | Invalid actions |\n";
  s += "|---|---|---:|---:|---:|---:|---:|\n";
  std::string last;
  for (const EvalSummary& r : rows) {
    char rate[64];
    std::snprintf(rate, sizeof rate, "%.2f | %.2f", r.success_mid, r.success_end);
    s += "| " + (r.scenario == last ? std::string() : r.scenario) + " | " + r.method + " | " + rate + " | " +
         FormatMeanStd(r.steps_to_success, 1) + " | " + FormatMeanStd(r.residual_entropy, 4) + " | " +
         FormatMeanStd(r.invalid_actions, 1) + " |\n";
    last = r.scenario;
  }
  return s;
}

StagedDir::StagedDir(const std::string& final_path) : final_(fs::path(final_path).lexically_normal().string()) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  const fs::path parent = fs::path(final_).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw IoError("cannot create output folder " + parent.string() + ": " + ec.message());
  tmp_ = final_ + ".partial-" + std::to_string(::getpid());
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec) || ec)
    throw IoError("cannot write to output folder " + (parent.empty() ? std::string(".") : parent.string()) + ": " +
                  (ec ? ec.message() : std::string("cannot create ") + tmp_));
  // Permission bits are not the whole story (read-only mounts, root): prove a file can be written.
  try {
    WriteTextFile(tmp_ + "/.probe", "");
  } catch (const IoError&) {
    fs::remove_all(tmp_, ec);
    throw IoError("cannot write to output folder " + tmp_);
  }
  fs::remove(tmp_ + "/.probe", ec);
}

StagedDir::~StagedDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void StagedDir::Commit() {
  std::error_code ec;
  const std::string old = final_ + ".old-" + std::to_string(::getpid());
  const bool had = fs::exists(final_, ec);
  if (had) {
    fs::rename(final_, old, ec);
    if (ec) throw IoError("cannot replace " + final_ + ": " + ec.message());
  }
  fs::rename(tmp_, final_, ec);
  if (ec) {
    if (had) fs::rename(old, final_, ec);
    throw IoError("cannot rename " + tmp_ + " to " + final_);
  }
  committed_ = true;
  if (had) fs::remove_all(old, ec);
}

}  // namespace qs
