// onboard_policy: an exported quadsearch policy (qs-export) run the way a robot would run it,
// with nothing but OpenCV: load the ONNX file, check its metadata, then one forward per env step,
// carrying h and c from step to step. Observations come from disk (qs-export --episode DIR), and
// the actions PolicyNet took on them, recorded beside them, are what the result is checked
// against.
//
//   onboard_policy MODEL.onnx EPISODE_DIR [--threads N] [--print] [--argmax] [--sample-seed S]
//
// It acts as the headline results do: each action is sampled from the policy's softmax, with a
// seeded stream of its own (SplitMix64, --sample-seed); --argmax takes the most probable action.
// Either way the check is that the model computes the function PolicyNet computed: its most
// probable action is the recorded one at every step (the observations are replayed from disk, so
// the action taken does not change what comes next).
//
// EPISODE_DIR holds steps.csv (step, episode_start, av0..av8, action, value, logit0..logit5) and,
// per step t and image the model reads, step-<tttt>-<depth|local_map|global_map>.png (8-bit, S x S).
// Prints one summary line; exits 0 if every action is the recorded one, 1 with a one-line error
// otherwise or on bad input. This file is self-contained on purpose: copy it to the robot.
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// The interface this program knows how to feed (deploy/apps/export/policy_metadata.h, kFormat).
constexpr const char* kFormat = "quadsearch-policy-step-1";

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// SplitMix64 (Steele et al. 2014): a seeded stream of uniform numbers in [0, 1), small enough to
// carry to a robot with this file.
struct SplitMix64 {
  uint64_t state;
  double NextUnit() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// The action whose softmax(logits) interval holds u (inverse CDF, in double).
int Sample(const float* logits, int n, double u) {
  double top = logits[0], total = 0;
  for (int a = 1; a < n; ++a) top = std::max(top, static_cast<double>(logits[a]));
  std::vector<double> p(static_cast<size_t>(n));
  for (int a = 0; a < n; ++a) total += p[static_cast<size_t>(a)] = std::exp(logits[a] - top);
  double cumulative = 0;
  for (int a = 0; a < n; ++a) {
    cumulative += p[static_cast<size_t>(a)] / total;
    if (u < cumulative) return a;
  }
  return n - 1;
}

// ONNX's ModelProto.metadata_props, read from the protobuf wire format directly: OpenCV's dnn
// does not expose them, and this program should need no protobuf library. Only the top level
// is walked (ir_version = 1, graph = 7, metadata_props = 14, an entry's key = 1, value = 2).
class OnnxMetadata {
 public:
  explicit OnnxMetadata(const std::string& path) : path_(path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Failure(path + ": cannot be read");
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
    bool ir_version = false, graph = false;
    if (!Walk(p, p + bytes.size(), [&](uint32_t field, uint32_t wire, const uint8_t* b, const uint8_t* e) {
          if (field == 1 && wire == 0) ir_version = true;
          if (field == 7 && wire == 2) graph = true;
          if (field == 14 && wire == 2) return ReadEntry(b, e);
          return true;
        }) || !ir_version || !graph)
      throw Failure(path + ": not an ONNX model (no ModelProto with an ir_version and a graph)");
  }

  // The value of key; Failure naming the key if it is missing.
  const std::string& Get(const std::string& key) const {
    const auto it = props_.find(key);
    if (it == props_.end()) throw Failure(path_ + ": ONNX model without metadata " + key);
    return it->second;
  }
  bool Has(const std::string& key) const { return props_.count(key) > 0; }
  int GetInt(const std::string& key) const {
    const std::string& v = Get(key);
    try {
      return std::stoi(v);
    } catch (const std::exception&) {
      throw Failure(path_ + ": metadata " + key + " = '" + v + "' is not a number");
    }
  }

 private:
  static bool Varint(const uint8_t*& p, const uint8_t* end, uint64_t* v) {
    *v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p == end) return false;
      const uint8_t byte = *p++;
      *v |= static_cast<uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return true;
    }
    return false;
  }
  // Calls fn(field, wire type, payload begin, payload end) for each field of one message; false
  // if the bytes are not a well-formed message or fn says so.
  template <typename Fn>
  static bool Walk(const uint8_t* p, const uint8_t* end, Fn fn) {
    while (p < end) {
      uint64_t tag, n;
      if (!Varint(p, end, &tag) || (tag >> 3) == 0) return false;
      const uint32_t field = static_cast<uint32_t>(tag >> 3), wire = tag & 7;
      const uint8_t* b = p;
      switch (wire) {
        case 0: if (!Varint(p, end, &n)) return false; break;
        case 1: if (end - p < 8) return false; p += 8; break;
        case 5: if (end - p < 4) return false; p += 4; break;
        case 2:
          if (!Varint(p, end, &n) || n > static_cast<uint64_t>(end - p)) return false;
          b = p;
          p += n;
          break;
        default: return false;  // groups (3, 4) are not in ONNX; anything else is not protobuf
      }
      if (!fn(field, static_cast<uint32_t>(wire), b, p)) return false;
    }
    return true;
  }
  bool ReadEntry(const uint8_t* b, const uint8_t* e) {
    std::string key, value;
    if (!Walk(b, e, [&](uint32_t field, uint32_t wire, const uint8_t* s, const uint8_t* t) {
          if (wire == 2 && field == 1) key.assign(reinterpret_cast<const char*>(s), t - s);
          if (wire == 2 && field == 2) value.assign(reinterpret_cast<const char*>(s), t - s);
          return true;
        }))
      return false;
    props_[key] = value;
    return true;
  }

  std::string path_;
  std::map<std::string, std::string> props_;
};

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) parts.push_back(part);
  return parts;
}

// One row of steps.csv: what the step's observation holds besides the images, and what
// PolicyNet computed on it.
struct RecordedStep {
  bool episode_start = false;
  std::vector<float> action_vector, logits;
  int action = 0;
  float value = 0;
};

std::vector<RecordedStep> ReadSteps(const std::string& path, int vector_size, int n_actions) {
  std::ifstream f(path);
  if (!f) throw Failure(path + ": cannot be read");
  std::string line;
  std::getline(f, line);  // header
  const size_t columns = 2 + vector_size + 2 + n_actions;
  std::vector<RecordedStep> steps;
  for (int row = 2; std::getline(f, line); ++row) {
    const std::vector<std::string> v = Split(line, ',');
    if (v.size() != columns)
      throw Failure(path + ":" + std::to_string(row) + ": " + std::to_string(v.size()) + " columns, expected " +
                    std::to_string(columns) + " (a model with another action vector or action count?)");
    RecordedStep s;
    try {
      s.episode_start = std::stoi(v[1]) != 0;
      for (int i = 0; i < vector_size; ++i) s.action_vector.push_back(std::stof(v[2 + i]));
      s.action = std::stoi(v[2 + vector_size]);
      s.value = std::stof(v[3 + vector_size]);
      for (int a = 0; a < n_actions; ++a) s.logits.push_back(std::stof(v[4 + vector_size + a]));
    } catch (const std::exception&) {
      throw Failure(path + ":" + std::to_string(row) + ": not a number");
    }
    steps.push_back(std::move(s));
  }
  if (steps.empty()) throw Failure(path + ": no steps");
  return steps;
}

// An S x S 8-bit image as the model's input: uint8 [1, 1, S, S], the bytes as they are (the
// model scales them).
cv::Mat ImageBlob(const std::string& path, int size) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw Failure(path + ": cannot be read as an image");
  if (img.type() != CV_8UC1 || img.rows != size || img.cols != size)
    throw Failure(path + ": not an 8-bit grey " + std::to_string(size) + "x" + std::to_string(size) + " image");
  const int shape[] = {1, 1, size, size};
  return img.reshape(1, 4, shape).clone();
}

int Run(int argc, char** argv) {
  std::vector<std::string> pos;
  int threads = -1;
  bool print = false, argmax = false;
  uint64_t sample_seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--print") print = true;
    else if (a == "--argmax") argmax = true;
    else if (a == "--sample-seed" && i + 1 < argc) sample_seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--help") {
      std::printf("usage: onboard_policy MODEL.onnx EPISODE_DIR [--threads N] [--print] [--argmax] [--sample-seed S]\n"
                  "Steps an exported policy (qs-export) over a recorded reference run with OpenCV's dnn and checks\n"
                  "every action against the one PolicyNet took (exit 0 if all match).\n\n"
                  "  --threads N   OpenCV's threads (unless given: OpenCV's own choice)\n"
                  "  --print       print every step's action and value\n"
                  "  --argmax      act by the most probable action (unless given: sampled from the softmax)\n"
                  "  --sample-seed S   seed of the sampling stream (unless given: 1)\n"
                  "  --help        this text\n");
      return 0;
    } else if (a.rfind("--", 0) == 0) throw Failure(a + ": unknown flag (usage: onboard_policy MODEL.onnx EPISODE_DIR [--threads N] [--print] [--argmax] [--sample-seed S])");
    else pos.push_back(a);
  }
  if (pos.size() != 2) throw Failure("usage: onboard_policy MODEL.onnx EPISODE_DIR [--threads N] [--print] [--argmax] [--sample-seed S]");
  const std::string model_path = pos[0], dir = pos[1];

  // What the model is and what it reads, from its metadata, before anything is run.
  const OnnxMetadata meta(model_path);
  if (!meta.Has("quadsearch.format") || meta.Get("quadsearch.format") != kFormat)
    throw Failure(model_path + ": not a model this program can feed (metadata quadsearch.format is '" +
                  (meta.Has("quadsearch.format") ? meta.Get("quadsearch.format") : std::string("missing")) +
                  "', expected '" + kFormat + "')");
  const int size = meta.GetInt("quadsearch.image_size"), n_actions = meta.GetInt("quadsearch.n_actions");
  const int state = meta.GetInt("quadsearch.state_size");
  const std::vector<std::string> inputs = Split(meta.Get("quadsearch.inputs"), ',');
  if (size < 1 || n_actions < 1 || state < 1) throw Failure(model_path + ": metadata sizes out of range");

  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(model_path);
  } catch (const cv::Exception& e) {
    throw Failure(model_path + ": OpenCV dnn cannot load it: " + e.err);
  }
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  if (threads > 0) cv::setNumThreads(threads);

  const int vector_size = meta.GetInt("quadsearch.action_vector_size");  // steps.csv has it even if unread
  if (vector_size < 1) throw Failure(model_path + ": metadata quadsearch.action_vector_size out of range");
  const std::vector<RecordedStep> steps = ReadSteps(dir + "/steps.csv", vector_size, n_actions);
  cv::Mat h = cv::Mat::zeros(1, state, CV_32F), c = cv::Mat::zeros(1, state, CV_32F);
  const std::vector<cv::String> out_names = {"logits", "value", "h_out", "c_out"};
  int differ = 0;
  double logit_err = 0, value_err = 0, seconds = 0;
  SplitMix64 stream{sample_seed};
  for (size_t t = 0; t < steps.size(); ++t) {
    const RecordedStep& s = steps[t];
    if (s.episode_start) {  // a new episode starts from a zero state
      h.setTo(0);
      c.setTo(0);
    }
    char prefix[32];
    std::snprintf(prefix, sizeof prefix, "/step-%04zu-", t);
    std::vector<std::pair<std::string, cv::Mat>> feed;
    for (const std::string& in : inputs) {
      if (in == "h") feed.emplace_back(in, h);
      else if (in == "c") feed.emplace_back(in, c);
      else if (in == "action_vector") feed.emplace_back(in, cv::Mat(1, vector_size, CV_32F, const_cast<float*>(s.action_vector.data())).clone());
      else feed.emplace_back(in, ImageBlob(dir + prefix + in + ".png", size));
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (auto& [name, blob] : feed) net.setInput(blob, name);
    std::vector<cv::Mat> out;
    try {
      net.forward(out, out_names);
    } catch (const cv::Exception& e) {
      throw Failure(model_path + ": forward failed: " + e.err);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const float* logits = out[0].ptr<float>();
    int action = 0;
    for (int a = 1; a < n_actions; ++a)
      if (logits[a] > logits[action]) action = a;
    double err = 0, scale = 1e-6;
    for (int a = 0; a < n_actions; ++a) {
      err = std::max(err, std::abs(static_cast<double>(logits[a]) - s.logits[a]));
      scale = std::max(scale, std::abs(static_cast<double>(s.logits[a])));
    }
    logit_err = std::max(logit_err, err / scale);
    value_err = std::max(value_err, std::abs(static_cast<double>(out[1].at<float>(0)) - s.value) /
                                        std::max(1.0, std::abs(static_cast<double>(s.value))));
    differ += action != s.action;
    const int acted = argmax ? action : Sample(logits, n_actions, stream.NextUnit());
    if (print)
      std::printf("step %zu: acts %d, most probable %d (recorded %d), value %.5f\n", t, acted, action, s.action,
                  out[1].at<float>(0));
    out[2].reshape(1, 1).copyTo(h);
    out[3].reshape(1, 1).copyTo(c);
  }
  std::printf("onboard_policy: %zu steps, %zu actions as recorded, %d differ; largest logit error %.2g (scaled), "
              "value error %.2g; %.3f ms per step (OpenCV %s dnn, batch 1)\n",
              steps.size(), steps.size() - differ, differ, logit_err, value_err, 1e3 * seconds / steps.size(),
              CV_VERSION);
  std::printf("onboard_policy: acted by %s\n", argmax ? "the most probable action (--argmax)"
                                                       : ("sampling (--sample-seed " + std::to_string(sample_seed) + ")").c_str());
  if (differ > 0) throw Failure(std::to_string(differ) + " of " + std::to_string(steps.size()) + " actions differ from the recorded ones");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "onboard_policy: %s\n", e.what());
    return 1;
  }
}
