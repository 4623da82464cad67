// `hns bench serve`: N participants on localhost, each pressing Start, then clicking
// every 200 ms; prints the time from a click sent to its waypoint applied (the
// server's "applied" reply), the frames each received per second, and the decision
// steps the server ran late.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "guide_server.hpp"
#include "transport.hpp"

namespace hns {

namespace {
using Clock = std::chrono::steady_clock;
using serve::Client;

// One bench participant: its connection and what it measured.
struct BenchClient {
  std::mutex mutex;
  std::map<long long, Clock::time_point> sent;
  std::vector<double> latency_ms;
  long frames = 0;
  bool playing = false;
  std::unique_ptr<Client> client;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

void bench_once(const Config& cfg, int sessions, double seconds) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hns-bench-serve-" + std::to_string(::getpid()) + "-" + std::to_string(sessions));
  std::filesystem::create_directories(dir);
  Config bench_cfg = cfg;
  bench_cfg.guide.episodes = 100000;  // no session ends during the bench
  ServeOptions options;
  options.port = 0;
  options.out_dir = dir.string();
  options.token = "bench";
  options.quiet = true;
  options.max_participants = sessions;
  serve::GuideServer server(bench_cfg, options, {});
  const int port = server.listen();
  std::thread io([&] { server.run(); });
  std::vector<std::unique_ptr<BenchClient>> clients;
  for (int i = 0; i < sessions; ++i) {
    auto c = std::make_unique<BenchClient>();
    BenchClient* b = c.get();
    Client::Handlers h;
    h.text = [b](const std::string& text) {
      const auto j = nlohmann::json::parse(text);
      std::lock_guard<std::mutex> lock(b->mutex);
      if (j["type"] == "phase") {
        b->playing = j["phase"] == "timed";
        if (j["phase"] == "break") b->client->send(R"({"type":"start"})");
      } else if (j["type"] == "applied") {
        const auto it = b->sent.find(j["seq"].get<long long>());
        if (it != b->sent.end())
          b->latency_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - it->second).count());
      }
    };
    h.binary = [b](const std::string&) {
      std::lock_guard<std::mutex> lock(b->mutex);
      ++b->frames;
    };
    {
      std::lock_guard<std::mutex> lock(b->mutex);
      b->client =
          std::make_unique<Client>("127.0.0.1", port, "/ws?token=bench&participant=bench" + std::to_string(i), h);
    }
    clients.push_back(std::move(c));
  }
  // Clicks every 200 ms on each session once it plays.
  const int view = cfg.observation.size * cfg.guide.view_scale;
  const auto t0 = Clock::now();
  long long seq = 0;
  long frames_at_start = 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (auto& c : clients) {
    std::lock_guard<std::mutex> lock(c->mutex);
    frames_at_start += c->frames;
  }
  const auto measured_from = Clock::now();
  while (Clock::now() - t0 < std::chrono::duration<double>(seconds)) {
    for (auto& c : clients) {
      std::lock_guard<std::mutex> lock(c->mutex);
      if (!c->playing) continue;
      ++seq;
      const int x = static_cast<int>(seq * 37 % view), y = static_cast<int>(seq * 53 % view);
      c->sent[seq] = Clock::now();
      c->client->send(R"({"type":"click","button":0,"x":)" + std::to_string(x) + ",\"y\":" + std::to_string(y) +
                      ",\"seq\":" + std::to_string(seq) + "}");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - measured_from).count();
  std::vector<double> latency;
  long frames = -frames_at_start;
  for (auto& c : clients) {
    std::lock_guard<std::mutex> lock(c->mutex);
    latency.insert(latency.end(), c->latency_ms.begin(), c->latency_ms.end());
    frames += c->frames;
  }
  clients.clear();
  server.stop();
  io.join();
  long steps = 0, late = 0, dropped = 0;
  for (const auto& [id, s] : server.finish()) {
    steps += s.steps;
    late += s.late_steps;
    dropped += s.dropped_frames;
  }
  std::filesystem::remove_all(dir);
  const double decision_hz = cfg.sim.time.physics_hz / double(cfg.sim.time.decision_every) * cfg.guide.time_scale;
  std::printf(
      "sessions=%d clicks=%zu input_to_effect_ms_median=%.2f input_to_effect_ms_p95=%.2f input_to_effect_ms_max=%.2f "
      "frames_per_s_per_session=%.1f decision_hz=%.0f decision_steps=%ld late_decision_steps=%ld dropped_frames=%ld\n",
      sessions, latency.size(), percentile(latency, 0.5), percentile(latency, 0.95), percentile(latency, 1.0),
      frames / elapsed / sessions, decision_hz, steps, late, dropped);
  std::fflush(stdout);
}
}  // namespace

void bench_serve(const Config& cfg, const std::vector<int>& sessions, double seconds) {
  std::printf("bench serve: %s, %d x %d px view, localhost, a click every 200 ms per session, %.0f s each\n",
              cfg.guide.setting.name().c_str(), cfg.observation.size * cfg.guide.view_scale,
              cfg.observation.size * cfg.guide.view_scale, seconds);
  for (int n : sessions) bench_once(cfg, n, seconds);
}

}  // namespace hns
