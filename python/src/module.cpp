// quadsearch._quadsearch: the pybind11 layer of the Python module. It checks what Python passes
// (every message names the argument), turns the library's errors into Python exceptions and
// wraps VecEnvCore's buffers as numpy arrays that are views, not copies: each array holds a
// reference to the VecEnvCore object, so the memory lives as long as any view does, even after
// close(). The Gymnasium-style API on top is pure Python (quadsearch/vector_env.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/imgproc.hpp>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "actor/tools/draw.h"
#include "actor/world/generate_world.h"
#include "common/config/scenario.h"
#include "common/config/text_config.h"
#include "common/error.h"
#include "python/src/vec_env.h"

namespace py = pybind11;

namespace qs::py_module {
namespace {

using qs::pyenv::VecEnvCore;

// A view of n-dimensional data at ptr, kept alive by owner.
template <typename T>
py::array View(py::object owner, T* ptr, std::vector<py::ssize_t> shape, const char* dtype = nullptr) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  const py::dtype dt = dtype ? py::dtype(dtype) : py::dtype::of<T>();
  return py::array(dt, shape, strides, ptr, owner);
}

py::dict ObservationViews(py::object owner, qs::pyenv::ObservationBuffers& b, int n, int s) {
  py::dict d;
  d["depth"] = View(owner, b.depth.data(), {n, s, s});
  d["local_map"] = View(owner, b.local_map.data(), {n, s, s});
  d["global_map"] = View(owner, b.global_map.data(), {n, s, s});
  d["action_vector"] = View(owner, b.action_vector.data(), {n, kActionVectorSize});
  return d;
}

// Every buffer once, as the arrays reset() and step() return (vector_env.py builds its tuples
// and dicts from these once).
py::dict Views(py::object self) {
  VecEnvCore& core = self.cast<VecEnvCore&>();
  const int n = core.num_envs(), s = core.obs_size();
  py::dict v;
  v["obs"] = ObservationViews(self, core.obs, n, s);
  v["final_obs"] = ObservationViews(self, core.final_obs, n, s);
  v["_final_obs"] = View(self, core.final_mask.data(), {n}, "?");
  v["reward"] = View(self, core.reward.data(), {n});
  v["terminated"] = View(self, core.terminated.data(), {n}, "?");
  v["truncated"] = View(self, core.truncated.data(), {n}, "?");
  v["mean_entropy"] = View(self, core.mean_entropy.data(), {n});
  v["mutual_information"] = View(self, core.mutual_information.data(), {n});
  v["invalid"] = View(self, core.invalid.data(), {n}, "?");
  v["success"] = View(self, core.success.data(), {n}, "?");
  v["pose"] = View(self, core.pose.data(), {n, 4});
  v["step"] = View(self, core.step.data(), {n});
  v["seed"] = View(self, core.seed.data(), {n});
  return v;
}

// actions as num_envs integers in [0, kNumActions); anything else raises naming "actions".
std::vector<int> CheckActions(const py::handle& obj, int num_envs) {
  py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error("actions: expected an array of " + std::to_string(num_envs) + " integers");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw py::type_error("actions: dtype " + std::string(py::str(a.dtype())) + " is not an integer dtype");
  }
  if (a.ndim() != 1 || a.shape(0) != num_envs) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error("actions: shape " + shape + ", expected (" + std::to_string(num_envs) + ",) for num_envs = " +
                          std::to_string(num_envs));
  }
  const auto ints = py::array_t<int64_t, py::array::forcecast>::ensure(a);
  const auto view = ints.unchecked<1>();
  std::vector<int> out(num_envs);
  for (int k = 0; k < num_envs; ++k) {
    const int64_t v = view(k);
    if (v < 0 || v >= kNumActions) {
      throw py::value_error("actions[" + std::to_string(k) + "] = " + std::to_string(v) +
                            " is out of range: allowed 0 .. " + std::to_string(kNumActions - 1));
    }
    out[k] = static_cast<int>(v);
  }
  return out;
}

void CheckEnvIndex(const VecEnvCore& core, int k) {
  if (k < 0 || k >= core.num_envs()) {
    throw py::index_error("env_index = " + std::to_string(k) + " is out of range: allowed 0 .. " +
                          std::to_string(core.num_envs() - 1));
  }
}

// A BGR picture as an RGB [H, W, 3] uint8 array (a copy: pictures are not per step).
py::array RgbArray(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  py::array_t<uint8_t> out(std::vector<py::ssize_t>{rgb.rows, rgb.cols, 3});
  for (int r = 0; r < rgb.rows; ++r) {
    std::memcpy(out.mutable_data(r, 0, 0), rgb.ptr(r), static_cast<size_t>(rgb.cols) * 3);
  }
  return out;
}

void CheckPxPerM(double px_per_m) {
  if (!(px_per_m >= 1.0 && px_per_m <= 400.0)) {
    throw py::value_error("px_per_m = " + std::to_string(px_per_m) + " is out of range: allowed 1 .. 400");
  }
}

}  // namespace
}  // namespace qs::py_module

PYBIND11_MODULE(_quadsearch, m) {
  using namespace qs::py_module;
  using qs::pyenv::VecEnvCore;
  m.doc() = "quadsearch's C++ vector env (BatchedEnv of SearchEnvs); use quadsearch.make_vec";

  static py::exception<qs::pyenv::ClosedError> closed(m, "ClosedEnvError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const qs::pyenv::ClosedError& e) {
      closed(e.what());
    } catch (const qs::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const qs::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  m.attr("NUM_ACTIONS") = qs::kNumActions;
  m.attr("ACTION_VECTOR_SIZE") = qs::kActionVectorSize;
  m.attr("SCENARIOS") = qs::ScenarioPresetNames();

  py::class_<VecEnvCore>(m, "VecEnvCore")
      .def(py::init([](const std::string& spec, int num_envs, std::optional<uint64_t> seed, int threads,
                       const std::vector<std::string>& overrides) {
             const qs::RunConfig cfg = qs::pyenv::LoadVecConfig(spec, overrides);
             // Without a seed the training worlds of the config (seeds.train_base), as qs-actor.
             return new VecEnvCore(cfg, num_envs, seed.value_or(cfg.seeds().train_base()), threads);
           }),
           py::arg("config"), py::arg("num_envs"), py::arg("seed"), py::arg("threads"), py::arg("overrides"))
      .def_property_readonly("num_envs", &VecEnvCore::num_envs)
      .def_property_readonly("obs_size", &VecEnvCore::obs_size)
      .def_property_readonly("threads", &VecEnvCore::threads)
      .def_property_readonly("max_steps", &VecEnvCore::max_steps)
      .def_property_readonly("closed", &VecEnvCore::closed)
      .def_property_readonly("seed_base", &VecEnvCore::seed_base)
      .def_property_readonly("config_text", [](const VecEnvCore& c) { return qs::ToTextConfig(c.config()); })
      .def("views", &Views)
      .def(
          "reset",
          [](VecEnvCore& c, std::optional<uint64_t> seed) {
            py::gil_scoped_release release;
            c.Reset(seed);
          },
          py::arg("seed") = py::none())
      .def("step",
           [](VecEnvCore& c, py::object actions) {
             if (c.closed()) throw qs::pyenv::ClosedError("step: the vector env is closed");
             const std::vector<int> a = CheckActions(actions, c.num_envs());
             py::gil_scoped_release release;
             c.Step(a.data());
           })
      .def(
          "greedy_action",
          [](VecEnvCore& c, int k) {
            if (c.closed()) throw qs::pyenv::ClosedError("greedy_action: the vector env is closed");
            CheckEnvIndex(c, k);
            py::gil_scoped_release release;
            return c.GreedyAction(k);
          },
          py::arg("env_index"))
      .def(
          "render_entropy",
          [](VecEnvCore& c, int k, double px_per_m) {
            if (c.closed()) throw qs::pyenv::ClosedError("render_entropy: the vector env is closed");
            CheckEnvIndex(c, k);
            CheckPxPerM(px_per_m);
            qs::SearchEnv& env = c.search_env(k);
            return RgbArray(qs::DrawEntropyTopDown(env.world(), env.belief(), px_per_m));
          },
          py::arg("env_index"), py::arg("px_per_m") = 60.0)
      .def(
          "native_steps",
          [](VecEnvCore& c, int steps, uint64_t seed) {
            // The benchmark's baseline (deploy/apps/bench/pyenv_bench.py): BatchedEnv::Step in a C++
            // loop with uniform random actions, no Python per step. Returns seconds. The views
            // keep the values of the last Python step until the next one.
            if (c.closed()) throw qs::pyenv::ClosedError("native_steps: the vector env is closed");
            if (steps < 1) throw py::value_error("steps = " + std::to_string(steps) + ": must be >= 1");
            py::gil_scoped_release release;
            return c.TimeNativeSteps(steps, seed);
          },
          py::arg("steps"), py::arg("seed"))
      .def("close", &VecEnvCore::Close);

  m.def(
      "render_world",
      [](const std::string& spec, uint64_t seed, const std::vector<std::string>& overrides, double px_per_m) {
        CheckPxPerM(px_per_m);
        const qs::RunConfig cfg = qs::pyenv::LoadVecConfig(spec, overrides);
        return RgbArray(qs::DrawWorldTopDown(qs::GenerateWorld(cfg.scenario(), seed), px_per_m));
      },
      py::arg("config"), py::arg("seed"), py::arg("overrides"), py::arg("px_per_m"));
}
