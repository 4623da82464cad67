#pragma once
// What the serve tests share: a participant's websocket connection that keeps its
// messages, a small fast config, a server running on its own thread.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "../../src/serve/guide_server.hpp"
#include "../../src/serve/transport.hpp"

namespace hns::serve_test {

using Json = nlohmann::json;
using namespace std::chrono_literals;

// A participant's connection that keeps every text message.
struct Participant {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<Json> messages;
  std::unique_ptr<serve::Client> client;
  Participant(int port, const std::string& resource) {
    serve::Client::Handlers h;
    h.text = [this](const std::string& t) {
      std::lock_guard<std::mutex> lock(mutex);
      messages.push_back(Json::parse(t));
      cv.notify_all();
    };
    client = std::make_unique<serve::Client>("127.0.0.1", port, resource, h);
  }
  // Waits for a message with this type (and phase, if given); the message (it and
  // those before it are used up, those after it kept).
  Json wait(const std::string& type, const std::string& phase = "") {
    std::unique_lock<std::mutex> lock(mutex);
    Json found;
    size_t at = 0;
    EXPECT_TRUE(cv.wait_for(lock, 20s,
                            [&] {
                              for (at = 0; at < messages.size(); ++at) {
                                const Json& m = messages[at];
                                if (m["type"] == type && (phase.empty() || m["phase"] == phase)) {
                                  found = m;
                                  return true;
                                }
                              }
                              return false;
                            }))
        << "no " << type << " " << phase;
    messages.erase(messages.begin(), messages.begin() + std::min(messages.size(), at + 1));
    return found;
  }
};

inline Config small_config() {
  Config cfg;
  cfg.observation.size = 32;
  cfg.sim.time.episode_seconds = 3;
  cfg.guide.setting = {2, 1};
  cfg.guide.episodes = 1;
  cfg.guide.time_scale = 4;  // 20 decision steps a second
  return cfg;
}

struct Running {
  serve::GuideServer server;
  int port;
  std::thread io;
  Running(const Config& cfg, const ServeOptions& o) : server(cfg, o, {}), port(server.listen()) {
    io = std::thread([this] { server.run(); });
  }
  ~Running() {
    server.stop();
    io.join();
  }
};

inline ServeOptions options(const std::string& dir) {
  ServeOptions o;
  o.port = 0;
  o.out_dir = dir;
  o.token = "t0ken";
  o.quiet = true;
  return o;
}

}  // namespace hns::serve_test
