// Reading what the services write, from outside, as an operator would: their logs (line by line,
// while they run) and the learner's metrics.jsonl. The debug lines parsed here are the learner's
// "update N batch by actor: ..." (learner_service.cpp) and the actor's "acting with weights vN
// (crc32c X)" (actor_service.cpp); both need --log-level debug.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace qs::testing {

// The complete lines appended to a file since the last call (a file that does not exist yet has
// none). A partial last line waits for its newline.
class LogTail {
 public:
  explicit LogTail(std::string path) : path_(std::move(path)) {}
  std::vector<std::string> NewLines() {
    std::vector<std::string> out;
    std::ifstream in(path_, std::ios::binary);
    if (!in) return out;
    in.seekg(static_cast<std::streamoff>(offset_));
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t start = 0;
    for (size_t nl; (nl = data.find('\n', start)) != std::string::npos; start = nl + 1) {
      out.push_back(data.substr(start, nl - start));
    }
    offset_ += start;
    return out;
  }

 private:
  std::string path_;
  size_t offset_ = 0;
};

// One actor's share of a learner batch.
struct ActorShare {
  uint64_t chunks = 0, min_version = 0, max_version = 0;
};
struct BatchLine {
  uint64_t update = 0;
  std::map<uint32_t, ActorShare> actors;
};

// "... update 7 batch by actor: actor 0: 3 chunks v6..v6; actor 1: 1 chunks v5..v6".
inline std::optional<BatchLine> ParseBatchLine(const std::string& line) {
  static const std::regex head(R"(update (\d+) batch by actor: (.*)$)");
  static const std::regex item(R"(actor (\d+): (\d+) chunks v(\d+)\.\.v(\d+))");
  std::smatch m;
  if (!std::regex_search(line, m, head)) return std::nullopt;
  BatchLine b;
  b.update = std::stoull(m[1]);
  const std::string rest = m[2];
  for (std::sregex_iterator it(rest.begin(), rest.end(), item), end; it != end; ++it) {
    b.actors[static_cast<uint32_t>(std::stoul((*it)[1]))] = {std::stoull((*it)[2]), std::stoull((*it)[3]),
                                                             std::stoull((*it)[4])};
  }
  return b;
}

// "... acting with weights v3 (crc32c 1a2b3c4d)": the version and the CRC-32C of the parameters.
struct ActingLine {
  uint64_t version = 0;
  uint32_t crc = 0;
};
inline std::optional<ActingLine> ParseActingLine(const std::string& line) {
  static const std::regex re(R"(acting with weights v(\d+) \(crc32c ([0-9a-f]{8})\))");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return ActingLine{std::stoull(m[1]), static_cast<uint32_t>(std::stoul(m[2], nullptr, 16))};
}

// The unsigned number after "key": in one metrics.jsonl line (protobuf's JSON: no space after the
// colon, 64-bit integers quoted), found by its own name: the keys these tests look up are distinct
// there, nested ones like "dropped":{"stale":...} included.
inline std::optional<uint64_t> JsonNumber(const std::string& line, const std::string& key) {
  const std::string needle = "\"" + key + "\":";
  const size_t at = line.find(needle);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = line.c_str() + at + needle.size();
  if (*begin == '"') ++begin;
  char* end = nullptr;
  const uint64_t v = std::strtoull(begin, &end, 10);
  if (end == begin) return std::nullopt;
  return v;
}

// Every line of a file.
inline std::vector<std::string> ReadLines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace qs::testing
