#include "deploy/apps/export/reference_episode.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "actor/env/search_env.h"
#include "common/config/scenario.h"
#include "common/error.h"
#include "deploy/apps/export/policy_metadata.h"
#include "proto/config.pb.h"

namespace qs::exporter {

std::vector<ReferenceStep> RunReferenceEpisodes(nn::PolicyNet* net, const RunConfig& cfg, uint64_t seed, int steps) {
  const nn::PolicyNetConfig& nc = net->config();
  const int64_t S = nc.image_size, plane = S * S, C = nc.inputs.channels(), A = nc.n_actions;
  const int64_t state = nc.state_size();
  SearchEnv env(ResolveScenario(cfg.scenario()), cfg.env(), nc.inputs);
  std::vector<float> h(state, 0.0f), c(state, 0.0f);
  std::vector<ReferenceStep> out;
  out.reserve(static_cast<size_t>(steps));
  const Observation* obs = &env.Reset(seed);
  bool start = true;
  Rng unused(0);  // greedy acting draws nothing
  while (static_cast<int>(out.size()) < steps) {
    ReferenceStep r;
    r.episode_start = start;
    r.planes.resize(static_cast<size_t>(C * plane));
    r.action_vector.resize(static_cast<size_t>(nc.action_vector_size));
    PackObservation(*obs, nc.inputs, r.planes.data(), r.action_vector.data());
    r.logits.resize(static_cast<size_t>(A));
    const uint8_t start_flag = start ? 1 : 0;
    int32_t action = 0;
    float logp = 0;
    nn::PolicyNet::ActInput in{nn::PackedObs(r.planes.data(), r.action_vector.data(), S, nc.inputs), &start_flag,
                               h.data(), c.data(), 1};
    net->Act(in, {h.data(), c.data(), &action, &logp, &r.value, r.logits.data()}, nn::ActMode::kGreedy, &unused);
    r.action = action;
    out.push_back(std::move(r));
    const StepResult res = env.Step(action);
    start = res.terminated || res.truncated;
    obs = start ? &env.Reset(++seed) : res.observation;
  }
  return out;
}

std::string ReferenceImageName(int64_t step, int image) {
  char name[64];
  std::snprintf(name, sizeof name, "step-%04lld-%s.png", static_cast<long long>(step), ImageInputName(image).c_str());
  return name;
}

void WriteReferenceEpisodes(const std::string& dir, const nn::PolicyNetConfig& cfg,
                            const std::vector<ReferenceStep>& steps) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("--episode " + dir + ": cannot create the folder (" + ec.message() + ")");
  const int S = static_cast<int>(cfg.image_size);
  const std::string csv_path = dir + "/steps.csv";
  std::ofstream csv(csv_path);
  if (!csv) throw IoError("cannot write " + csv_path);
  csv << "step,episode_start";
  for (int64_t i = 0; i < cfg.action_vector_size; ++i) csv << ",av" << i;
  csv << ",action,value";
  for (int64_t a = 0; a < cfg.n_actions; ++a) csv << ",logit" << a;
  csv << "\n";
  csv.precision(9);
  for (size_t t = 0; t < steps.size(); ++t) {
    const ReferenceStep& r = steps[t];
    int j = 0;
    for (int k = 0; k < nn::PolicyNetConfig::kImages; ++k) {
      if (!cfg.inputs.image[k]) continue;
      const cv::Mat img(S, S, CV_8UC1, const_cast<uint8_t*>(r.planes.data()) + static_cast<size_t>(j++) * S * S);
      const std::string path = dir + "/" + ReferenceImageName(static_cast<int64_t>(t), k);
      if (!cv::imwrite(path, img)) throw IoError("cannot write " + path);
    }
    csv << t << "," << (r.episode_start ? 1 : 0);
    for (float v : r.action_vector) csv << "," << v;
    csv << "," << r.action << "," << r.value;
    for (float l : r.logits) csv << "," << l;
    csv << "\n";
  }
  csv.close();
  if (!csv) throw IoError("cannot write " + csv_path);
}

}  // namespace qs::exporter
