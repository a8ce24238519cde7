#include "learner/replay/replay_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "common/json.h"
#include "learner/replay/rollout_files.h"

namespace qs {
namespace {

using EpisodeKey = std::tuple<uint32_t, uint32_t, uint64_t>;

// Six digits: these are summaries for a reader, not data to compute with.
std::string Number(double v) { return JsonNumber(v, "%.6g"); }

}  // namespace

RolloutStats ComputeRolloutStats(const std::vector<std::string>& files) {
  RolloutStats st;
  std::set<std::tuple<std::string, uint32_t, uint32_t, uint64_t>> chunk_keys;
  std::map<EpisodeKey, StoredEpisode> episodes;
  auto episode = [&](uint32_t a, uint32_t e, uint64_t n) -> StoredEpisode& {
    StoredEpisode& ep = episodes[{a, e, n}];
    ep.actor = a;
    ep.env = e;
    ep.episode = n;
    return ep;
  };
  RolloutRecord record;
  for (const std::string& path : files) {
    RolloutFileReader reader(path);
    RolloutFileStats fs;
    fs.path = path;
    fs.unfinished = reader.unfinished();
    fs.bytes = reader.file_size();
    while (reader.Next(&record)) {
      switch (record.kind_case()) {
        case RolloutRecord::kRun: st.runs.insert(record.run().run_id()); break;
        case RolloutRecord::kChunk: {
          const RolloutChunk& c = record.chunk();
          ++fs.chunks;
          st.steps += static_cast<uint64_t>(std::max(0, c.num_steps()));
          st.policy_versions.insert(c.policy_version());
          st.actors.insert(c.actor_id());
          if (!chunk_keys.insert({c.run_id(), c.actor_id(), c.env_id(), c.chunk_index()}).second) ++st.duplicate_chunks;
          // Steps per episode, for render's choice; consecutive equal ids are one run of steps.
          for (int t = 0; t < c.episode_ids_size();) {
            int u = t;
            while (u < c.episode_ids_size() && c.episode_ids(u) == c.episode_ids(t)) ++u;
            episode(c.actor_id(), c.env_id(), c.episode_ids(t)).stored_steps += static_cast<uint64_t>(u - t);
            t = u;
          }
          break;
        }
        case RolloutRecord::kEpisode: {
          const EpisodeSummary& s = record.episode();
          ++fs.episodes;
          st.return_sum += s.episode_return();
          st.successes += s.success();
          StoredEpisode& ep = episode(s.actor_id(), s.env_id(), s.episode_id());
          ep.has_summary = true;
          ep.steps = s.steps();
          ep.episode_return = s.episode_return();
          ep.success = s.success();
          break;
        }
        case RolloutRecord::KIND_NOT_SET: break;  // RolloutFileReader never returns one
      }
    }
    fs.problems = reader.problems();
    st.chunks += fs.chunks;
    st.episodes += fs.episodes;
    st.files.push_back(std::move(fs));
  }
  for (auto& [key, ep] : episodes) st.episode_list.push_back(ep);
  return st;
}

std::string RolloutStatsText(const RolloutStats& st, bool list_episodes) {
  std::ostringstream os;
  uint64_t unfinished = 0, problems = 0;
  for (const auto& f : st.files) {
    unfinished += f.unfinished;
    problems += f.problems.size();
  }
  std::string runs;
  for (const auto& r : st.runs) {
    if (!runs.empty()) runs += ", ";
    runs += r;
  }
  os << "files            " << st.files.size() << " (" << unfinished << " unfinished)\n";
  os << "runs             " << (runs.empty() ? "-" : runs) << "\n";
  os << "chunks           " << st.chunks << " (" << st.steps << " steps, " << st.duplicate_chunks << " duplicate keys)\n";
  if (st.policy_versions.empty()) {
    os << "policy versions  -\n";
  } else {
    os << "policy versions  " << *st.policy_versions.begin() << " .. " << *st.policy_versions.rbegin() << " ("
       << st.policy_versions.size() << " distinct)\n";
  }
  std::string actors;
  for (uint32_t a : st.actors) {
    if (!actors.empty()) actors += " ";
    actors += std::to_string(a);
  }
  os << "actors           " << st.actors.size() << (actors.empty() ? "" : " (ids " + actors + ")") << "\n";
  os << "episodes         " << st.episodes;
  if (st.episodes > 0) {
    os << " (mean return " << Number(st.return_sum / st.episodes) << ", success rate "
       << Number(static_cast<double>(st.successes) / st.episodes) << ")";
  }
  os << "\n";
  os << "corrupt records  " << problems << "\n";
  for (const auto& f : st.files) {
    for (const auto& p : f.problems)
      os << "  " << f.path << " at offset " << p.offset << ": " << p.reason << " (" << p.skipped_bytes << " bytes skipped)\n";
  }
  os << "unfinished files " << unfinished << "\n";
  for (const auto& f : st.files) {
    if (f.unfinished) os << "  " << f.path << " (" << f.bytes << " bytes, " << f.chunks << " chunks)\n";
  }
  if (list_episodes) {
    os << "episodes (actor/env/episode: stored steps, summary)\n";
    for (const auto& e : st.episode_list) {
      os << "  " << e.actor << "/" << e.env << "/" << e.episode << ": " << e.stored_steps << " steps stored";
      if (e.has_summary) {
        os << ", " << e.steps << " steps, return " << Number(e.episode_return) << (e.success ? ", success" : ", no success");
      } else {
        os << ", no summary";
      }
      os << "\n";
    }
  }
  return os.str();
}

std::string RolloutStatsJson(const RolloutStats& st, bool list_episodes) {
  std::ostringstream os;
  os << "{\"files\": [";
  for (size_t i = 0; i < st.files.size(); ++i) {
    const auto& f = st.files[i];
    os << (i ? ", " : "") << "{\"path\": " << JsonQuote(f.path) << ", \"unfinished\": " << (f.unfinished ? "true" : "false")
       << ", \"bytes\": " << f.bytes << ", \"chunks\": " << f.chunks << ", \"episodes\": " << f.episodes
       << ", \"corrupt_records\": " << f.problems.size() << "}";
  }
  os << "], \"runs\": [";
  bool first = true;
  for (const auto& r : st.runs) {
    os << (first ? "" : ", ") << JsonQuote(r);
    first = false;
  }
  os << "], \"chunks\": " << st.chunks << ", \"steps\": " << st.steps << ", \"duplicate_chunks\": " << st.duplicate_chunks
     << ", \"episodes\": " << st.episodes;
  os << ", \"policy_versions\": {\"min\": "
     << (st.policy_versions.empty() ? "null" : std::to_string(*st.policy_versions.begin())) << ", \"max\": "
     << (st.policy_versions.empty() ? "null" : std::to_string(*st.policy_versions.rbegin()))
     << ", \"count\": " << st.policy_versions.size() << "}";
  os << ", \"actors\": [";
  first = true;
  for (uint32_t a : st.actors) {
    os << (first ? "" : ", ") << a;
    first = false;
  }
  os << "], \"mean_return\": " << (st.episodes ? Number(st.return_sum / st.episodes) : "null")
     << ", \"success_rate\": " << (st.episodes ? Number(static_cast<double>(st.successes) / st.episodes) : "null");
  os << ", \"corrupt_records\": [";
  first = true;
  for (const auto& f : st.files) {
    for (const auto& p : f.problems) {
      os << (first ? "" : ", ") << "{\"file\": " << JsonQuote(f.path) << ", \"offset\": " << p.offset
         << ", \"skipped_bytes\": " << p.skipped_bytes << ", \"reason\": " << JsonQuote(p.reason) << "}";
      first = false;
    }
  }
  os << "], \"unfinished_files\": [";
  first = true;
  for (const auto& f : st.files) {
    if (!f.unfinished) continue;
    os << (first ? "" : ", ") << JsonQuote(f.path);
    first = false;
  }
  os << "]";
  if (list_episodes) {
    os << ", \"episode_list\": [";
    for (size_t i = 0; i < st.episode_list.size(); ++i) {
      const auto& e = st.episode_list[i];
      os << (i ? ", " : "") << "{\"id\": \"" << e.actor << "/" << e.env << "/" << e.episode
         << "\", \"stored_steps\": " << e.stored_steps << ", \"summary\": " << (e.has_summary ? "true" : "false");
      if (e.has_summary)
        os << ", \"steps\": " << e.steps << ", \"return\": " << Number(e.episode_return)
           << ", \"success\": " << (e.success ? "true" : "false");
      os << "}";
    }
    os << "]";
  }
  os << "}\n";
  return os.str();
}

}  // namespace qs
