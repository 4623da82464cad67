// hns._core: the C++ side of the Python package (src/python/hns/__init__.py wraps
// it in the PettingZoo-shaped ParallelEnv, VecEnv, Dataset and Policy).
//
// Arrays cross as numpy arrays the C++ writes into directly; the long calls
// (stepping, rendering stacks, forward passes) release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hns/config/config.hpp"
#include "hns/data/dataset.hpp"
#include "hns/env/env.hpp"
#include "hns/render/observer.hpp"
#include "hns/render/seeker_maps.hpp"
#ifdef HNS_WITH_TORCH
#include "hns/learn/policy.hpp"
#include "hns/learn/train.hpp"
#endif

namespace py = pybind11;
using namespace hns;

namespace {

using Bytes = py::array_t<uint8_t, py::array::c_style>;
using Floats = py::array_t<float, py::array::c_style>;

Bytes stacks_array(int n, int seekers, const Config& cfg) {
  const int c = cfg.observation.frames * 4, size = cfg.observation.size;
  return Bytes({n, seekers, c, size, size});
}

// Defaults, then the YAML files in order, then key=value overrides (as the CLI).
Config make_config(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                   const std::optional<std::string>& base_yaml) {
  Config base;
  if (base_yaml) apply_yaml(base, *base_yaml, "the stored config");
  return load_configs(base, files, overrides);
}

Floats poses_array(const std::vector<Agent>& agents) {
  Floats out({static_cast<int>(agents.size()), 3});
  auto p = out.mutable_unchecked<2>();
  for (size_t i = 0; i < agents.size(); ++i) {
    p(i, 0) = float(agents[i].pose.position.x());
    p(i, 1) = float(agents[i].pose.position.y());
    p(i, 2) = float(agents[i].pose.yaw);
  }
  return out;
}

py::dict step_dict(const EnvStep& r) {
  py::dict d;
  d["captures"] = r.captures;
  d["terminated"] = r.terminated;
  d["truncated"] = r.truncated;
  return d;
}

// One episode's arrays as stored, plus its attrs.
py::dict episode_arrays(const EpisodeRecord& r) {
  const int T = r.num_steps, S = r.seekers(), H = r.hiders();
  auto floats = [](const std::vector<float>& v, std::vector<py::ssize_t> shape) {
    Floats a(shape);
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  auto bytes = [](const std::vector<uint8_t>& v, std::vector<py::ssize_t> shape) {
    Bytes a(shape);
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::dict d;
  d["seekers_pose"] = floats(r.seekers_pose, {T + 1, S, 3});
  d["hiders_pose"] = floats(r.hiders_pose, {T + 1, H, 3});
  d["hiders_alive"] = bytes(r.hiders_alive, {T + 1, H});
  d["controller"] = bytes(r.controller, {T, S});
  d["waypoint"] = floats(r.waypoint, {T, S, 2});
  py::array_t<double> obstacles({static_cast<int>(r.obstacles.size()), 4});
  auto o = obstacles.mutable_unchecked<2>();
  for (size_t k = 0; k < r.obstacles.size(); ++k) {
    o(k, 0) = static_cast<double>(r.obstacles[k].type);
    o(k, 1) = r.obstacles[k].position.x();
    o(k, 2) = r.obstacles[k].position.y();
    o(k, 3) = r.obstacles[k].yaw;
  }
  d["obstacles"] = obstacles;
  return d;
}

py::dict episode_attrs(const EpisodeRecord& r) {
  py::dict a;
  a["seed"] = r.seed;
  a["setting"] = r.setting.name();
  a["index"] = r.index;
  a["num_seekers"] = r.seekers();
  a["num_hiders"] = r.hiders();
  a["success"] = r.success;
  a["num_steps"] = r.num_steps;
  a["last_capture_s"] = r.last_capture_s;
  a["interventions"] = r.interventions;
  a["human_seconds"] = r.human_seconds;
  a["truncated"] = r.truncated;
  return a;
}

// Every decision step's stacks of every seeker, rendered as hns train draws them.
Bytes render_stacks(const EpisodeRecord& r, const Config& cfg) {
  Bytes out = stacks_array(r.num_steps + 1, r.seekers(), cfg);
  uint8_t* p = out.mutable_data();
  {
    py::gil_scoped_release release;
    TeamObserver observer(cfg.sim, cfg.observation);
    replay_observed(r, observer, [&](int t, TeamObserver& o) {
      for (int s = 0; s < r.seekers(); ++s) o.stack(s, p + (static_cast<size_t>(t) * r.seekers() + s) * o.stack_bytes());
    });
  }
  return out;
}

void bind_config(py::module_& m) {
  py::class_<Config>(m, "Config", "A resolved hns config (defaults, YAML files, overrides)")
      .def(py::init(&make_config), py::arg("files") = std::vector<std::string>{},
           py::arg("overrides") = std::vector<std::string>{}, py::arg("base_yaml") = std::nullopt)
      .def_property_readonly("yaml", [](const Config& c) { return to_yaml(c); })
      .def_property_readonly("observation_size", [](const Config& c) { return c.observation.size; })
      .def_property_readonly("frames", [](const Config& c) { return c.observation.frames; })
      .def_property_readonly("channels", [](const Config& c) { return c.observation.frames * 4; })
      .def_property_readonly("arena_half_size", [](const Config& c) { return c.sim.arena.half_size; })
      .def_property_readonly("decision_seconds",
                             [](const Config& c) { return double(c.sim.time.decision_every) / c.sim.time.physics_hz; })
      .def_property_readonly("episode_seconds", [](const Config& c) { return c.sim.time.episode_seconds; });
}

// VecEnv with its two output buffers, handed to Python without copies.
struct PyVecEnv {
  std::unique_ptr<VecEnv> env;
  Bytes obs, final_obs;
};

void bind_env(py::module_& m) {
  py::class_<SeekerEnv>(m, "Env", "One arena episode at a time (hns.ParallelEnv wraps it)")
      .def(py::init([](const Config& cfg, const std::string& setting, uint64_t seed) {
             return new SeekerEnv(cfg, parse_setting(setting), seed);
           }),
           py::arg("config"), py::arg("setting"), py::arg("seed"))
      .def("reset", [](SeekerEnv& e, std::optional<uint64_t> seed) {
             py::gil_scoped_release release;
             e.reset(seed);
           }, py::arg("seed") = std::nullopt)
      .def("step", [](SeekerEnv& e, const std::vector<std::optional<std::pair<double, double>>>& actions) {
             std::vector<std::optional<Vec2>> a;
             for (const auto& xy : actions) a.push_back(xy ? std::optional<Vec2>(Vec2(xy->first, xy->second)) : std::nullopt);
             EnvStep r;
             {
               py::gil_scoped_release release;
               r = e.step(a);
             }
             return step_dict(r);
           })
      .def("observe", [](const SeekerEnv& e) {
             const int c = e.config().observation.frames * 4, size = e.config().observation.size;
             Bytes out({e.seekers(), c, size, size});
             e.observe(out.mutable_data());
             return out;
           })
      .def("render", [](SeekerEnv& e, int size) {
             Bytes out({size, size, 3});
             std::vector<uint8_t> rgb;
             {
               py::gil_scoped_release release;
               rgb = e.render(size);
             }
             std::copy(rgb.begin(), rgb.end(), out.mutable_data());
             return out;
           }, py::arg("size") = 312)
      .def("seeker_poses", [](const SeekerEnv& e) { return poses_array(e.world().seekers()); })
      .def("hider_poses", [](const SeekerEnv& e) { return poses_array(e.world().hiders()); })
      .def("hiders_alive", [](const SeekerEnv& e) {
             std::vector<int> alive;
             for (const auto& h : e.world().hiders()) alive.push_back(h.alive ? 1 : 0);
             return alive;
           })
      .def_property_readonly("hiders_left", [](const SeekerEnv& e) { return e.world().hiders_left(); })
      .def_property_readonly("time", [](const SeekerEnv& e) { return e.world().time(); })
      .def_property_readonly("decision_step", [](const SeekerEnv& e) { return e.episode().decision_step(); })
      .def_property_readonly("episode_index", &SeekerEnv::episode_index)
      .def_property_readonly("episode_seed", &SeekerEnv::episode_seed)
      .def_property_readonly("done", &SeekerEnv::done)
      .def_property_readonly("seekers", &SeekerEnv::seekers)
      .def_property_readonly("hiders", [](const SeekerEnv& e) { return e.setting().hiders; });

  py::class_<PyVecEnv>(m, "VecEnv", "n arenas stepped together on C++ threads, GIL released")
      .def(py::init([](const Config& cfg, const std::string& setting, int n, uint64_t seed, int threads) {
             auto* v = new PyVecEnv{std::make_unique<VecEnv>(cfg, parse_setting(setting), n, seed, threads), {}, {}};
             v->obs = stacks_array(n, v->env->env(0).seekers(), cfg);
             v->final_obs = stacks_array(n, v->env->env(0).seekers(), cfg);
             return v;
           }),
           py::arg("config"), py::arg("setting"), py::arg("n"), py::arg("seed"), py::arg("threads") = 0)
      .def_property_readonly("num_envs", [](const PyVecEnv& v) { return v.env->size(); })
      .def_property_readonly("seekers", [](const PyVecEnv& v) { return v.env->env(0).seekers(); })
      // The observations are VecEnv's own buffer, rewritten by every reset and step.
      .def("reset", [](PyVecEnv& v, std::optional<uint64_t> seed) {
             uint8_t* obs = v.obs.mutable_data();
             {
               py::gil_scoped_release release;
               v.env->reset(seed);
               v.env->observe(obs);
             }
             return v.obs;
           }, py::arg("seed") = std::nullopt)
      // actions: float32 [n, S, 2] (NaN: that seeker's heuristic) or None (all heuristic).
      .def("step", [](PyVecEnv& v, std::optional<Floats> actions) {
             const int n = v.env->size(), S = v.env->env(0).seekers();
             if (actions && (actions->ndim() != 3 || actions->shape(0) != n || actions->shape(1) != S ||
                             actions->shape(2) != 2))
               throw py::value_error("actions must be float32 [" + std::to_string(n) + ", " + std::to_string(S) + ", 2]");
             py::array_t<int> captures(n);
             py::array_t<bool> terminated(n), truncated(n);
             std::vector<EnvStep> r;
             uint8_t* obs = v.obs.mutable_data();
             uint8_t* final_obs = v.final_obs.mutable_data();
             {
               py::gil_scoped_release release;
               r = v.env->step(actions ? actions->data() : nullptr, obs, final_obs);
             }
             for (int i = 0; i < n; ++i) {
               captures.mutable_data()[i] = r[i].captures;
               terminated.mutable_data()[i] = r[i].terminated;
               truncated.mutable_data()[i] = r[i].truncated;
             }
             return py::make_tuple(v.obs, captures, terminated, truncated, v.final_obs);
           }, py::arg("actions") = std::nullopt)
      .def("seeker_poses", [](PyVecEnv& v, int i) { return poses_array(v.env->env(i).world().seekers()); });

  m.def("bench_env", [](const Config& cfg, const std::string& setting, int n, int steps, int threads) {
    EnvBenchResult r;
    {
      py::gil_scoped_release release;
      r = bench_env(cfg, parse_setting(setting), n, steps, threads);
    }
    py::dict d;
    d["envs"] = r.envs;
    d["threads"] = r.threads;
    d["agent_steps"] = r.agent_steps;
    d["seconds"] = r.seconds;
    d["agent_steps_per_s"] = r.agent_steps_per_s();
    return d;
  }, "The C++ loop alone (no Python): VecEnv stepped with heuristic actions", py::arg("config"), py::arg("setting"),
        py::arg("n"), py::arg("steps"), py::arg("threads") = 0);
}

void bind_dataset(py::module_& m) {
  py::class_<DatasetReader>(m, "DatasetReader", "An hns dataset (.h5)")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("config_yaml", &DatasetReader::config_yaml)
      .def_property_readonly("episodes", &DatasetReader::episodes)
      .def("attrs", [](const DatasetReader& d, const std::string& name) { return episode_attrs(d.read(name)); })
      .def("arrays", [](const DatasetReader& d, const std::string& name) { return episode_arrays(d.read(name)); })
      .def("stacks", [](const DatasetReader& d, const std::string& name, const Config& cfg) {
             return render_stacks(d.read(name), cfg);
           }, py::arg("name"), py::arg("config"));
}

#ifdef HNS_WITH_TORCH
void bind_policy(py::module_& m) {
  py::class_<LearnedPolicy, std::shared_ptr<LearnedPolicy>>(m, "LearnedPolicy", "A trained policy (run folder or checkpoint)")
      .def(py::init([](const std::string& path, const Config& cfg) { return LearnedPolicy::load(path, cfg); }),
           py::arg("path"), py::arg("config"))
      .def_property_readonly("method", &LearnedPolicy::method)
      .def_property_readonly("path", &LearnedPolicy::path)
      .def_property_readonly("input_channels", &LearnedPolicy::input_channels)
      .def_property_readonly("input_size", &LearnedPolicy::input_size)
      .def("predict", [](LearnedPolicy& p, Bytes stacks, Floats positions) {
             if (positions.ndim() != 2 || positions.shape(1) != 2 || stacks.ndim() != 4 ||
                 stacks.shape(0) != positions.shape(0))
               throw py::value_error("predict(stacks uint8 [n, C, H, W], positions float32 [n, 2])");
             if (stacks.shape(1) != p.input_channels() || stacks.shape(2) != p.input_size() ||
                 stacks.shape(3) != p.input_size())
               throw py::value_error(p.path() + " takes stacks of " + std::to_string(p.input_channels()) + " x " +
                                     std::to_string(p.input_size()) + " x " + std::to_string(p.input_size()) +
                                     ", not " + std::to_string(stacks.shape(1)) + " x " +
                                     std::to_string(stacks.shape(2)) + " x " + std::to_string(stacks.shape(3)) +
                                     " (observation.size of the environment)");
             const auto n = positions.shape(0);
             std::vector<Vec2> at;
             for (py::ssize_t i = 0; i < n; ++i) at.emplace_back(positions.at(i, 0), positions.at(i, 1));
             std::vector<Vec2> out;
             {
               py::gil_scoped_release release;
               out = p.predict(stacks.data(), at);
             }
             Floats result({n, py::ssize_t(2)});
             for (py::ssize_t i = 0; i < n; ++i) {
               result.mutable_at(i, 0) = float(out[i].x());
               result.mutable_at(i, 1) = float(out[i].y());
             }
             return result;
           }, py::arg("stacks"), py::arg("positions"));
}
#endif

// ParallelEnv's render_mode="human": an RGB frame in a window (OpenCV's highgui,
// as hns guide's window), refreshed without blocking.
void bind_window(py::module_& m) {
  m.def("show_image", [](const std::string& title, const Bytes& rgb) {
    if (rgb.ndim() != 3 || rgb.shape(2) != 3) throw std::invalid_argument("show_image: an RGB array [H, W, 3]");
    const cv::Mat view(static_cast<int>(rgb.shape(0)), static_cast<int>(rgb.shape(1)), CV_8UC3,
                       const_cast<uint8_t*>(rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
    cv::namedWindow(title, cv::WINDOW_GUI_NORMAL | cv::WINDOW_AUTOSIZE);
    cv::imshow(title, bgr);
    cv::waitKey(1);
  });
  m.def("close_window", [](const std::string& title) { cv::destroyWindow(title); });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "hns C++ core: environments, datasets and policies";
  m.attr("__version__") = HNS_VERSION;
  // One line per error, as the CLI gives them.
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<DatasetError>(m, "DatasetError", PyExc_OSError);
  py::register_exception<RenderError>(m, "RenderError", PyExc_RuntimeError);
  bind_config(m);
  bind_env(m);
  bind_dataset(m);
  bind_window(m);
#ifdef HNS_WITH_TORCH
  py::register_exception<TrainError>(m, "TrainError", PyExc_ValueError);
  bind_policy(m);
  m.attr("has_torch") = true;
#else
  m.attr("has_torch") = false;
#endif
}
