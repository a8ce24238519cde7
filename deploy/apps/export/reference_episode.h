// A reference run of a policy in SearchEnv, to check an exported model against: the
// observations of consecutive episodes (world seeds seed, seed + 1, ...) up to a number of
// steps, with what PolicyNet::Act (argmax actions) computed at each step. The export tests feed
// the same observations to OpenCV's dnn; `qs-export --episode DIR` writes them to disk for the
// onboard example (deploy/examples/onboard_policy.cpp).
//
// On disk, DIR/ holds per step t the images the network reads, step-<t>-<depth|local_map|
// global_map>.png (8-bit grey, S x S, the observation's bytes), and DIR/steps.csv with one row per
// step: step, episode_start, av0..av(V-1), action, value, logit0..logit(A-1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/config_fwd.h"
#include "common/nn/policy_net.h"

namespace qs::exporter {

struct ReferenceStep {
  bool episode_start = false;        // h and c are zeroed before this step
  std::vector<uint8_t> planes;       // [C, S, S]: the images the network reads, in image order
  std::vector<float> action_vector;  // [V]
  int action = 0;                    // argmax of the logits
  float value = 0;
  std::vector<float> logits;         // [A]
};

// Steps SearchEnv (cfg's scenario and env, the images net reads) with net's argmax actions for
// `steps` steps over consecutive episodes from world seed `seed`. One thread.
std::vector<ReferenceStep> RunReferenceEpisodes(nn::PolicyNet* net, const RunConfig& cfg, uint64_t seed, int steps);

// Writes the layout above into dir (created if missing). IoError naming the file that fails.
void WriteReferenceEpisodes(const std::string& dir, const nn::PolicyNetConfig& cfg,
                            const std::vector<ReferenceStep>& steps);

// The file name of step t's image k ("step-0042-depth.png").
std::string ReferenceImageName(int64_t step, int image);

}  // namespace qs::exporter
