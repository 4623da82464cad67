// The experimenter's page of hns guide --serve: its JSON shapes every state a
// participant can be in; a session (through a fake Outbox) reports its phase, episodes,
// last input and lateness, and a pause is not lateness; over real sockets the page and
// its JSON take the experimenter's token alone, list the study's participants from the
// start, and follow one through a session.
#include "../../src/serve/experimenter.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>

#include "../scratch.hpp"
#include "serve_helpers.hpp"

namespace hns {
namespace {

using namespace serve_test;
using serve::ParticipantRow;
using serve::SessionStatus;

// A plain HTTP GET on localhost: the status code and the body.
std::pair<int, std::string> http_get(int port, const std::string& resource) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
  const timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return {0, ""};
  }
  const std::string request = "GET " + resource + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  ::send(fd, request.data(), request.size(), 0);
  std::string reply;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) reply.append(buffer, static_cast<size_t>(n));
  ::close(fd);
  const size_t body = reply.find("\r\n\r\n");
  if (reply.size() < 12 || body == std::string::npos) return {0, reply};
  return {std::stoi(reply.substr(9, 3)), reply.substr(body + 4)};
}

// The experimenter's JSON; a failed test where it is not served.
Json study(int port, const std::string& token = "exp3r") {
  const auto [status, body] = http_get(port, "/experimenter.json?token=" + token);
  EXPECT_EQ(status, 200) << body;
  return status == 200 ? Json::parse(body) : Json::object();
}

Json row_of(const Json& study, const std::string& id) {
  for (const Json& p : study["participants"])
    if (p["id"] == id) return p;
  ADD_FAILURE() << "no row for " << id;
  return Json::object();
}

// Polls the experimenter's JSON until the participant's row passes `ok` (20 s at most).
template <class Ok>
Json wait_row(int port, const std::string& id, Ok ok) {
  Json row;
  for (int i = 0; i < 400; ++i) {
    row = row_of(study(port), id);
    if (ok(row)) return row;
    std::this_thread::sleep_for(50ms);
  }
  ADD_FAILURE() << "row of " << id << " never got there: " << row.dump();
  return row;
}

TEST(GuideServeExperimenter, TheStatusJsonShapesEveryState) {
  SessionStatus playing;
  playing.phase = "timed";
  playing.episodes = 2;
  playing.minutes = 1.234;
  playing.input_age_s = 3.04;
  playing.stats.steps = 40;
  playing.stats.late_steps = 1;
  playing.stats.last_late_ms = 2.26;
  playing.stats.max_late_ms = 260.04;
  SessionStatus done = playing, failed = playing, fresh;
  done.phase = "done";
  failed.phase = "failed";
  failed.stats.failure = "No space left on device";
  fresh.phase = "break";
  const std::vector<ParticipantRow> rows{{"absent", true, false, std::nullopt},
                                         {"playing", true, true, playing},
                                         {"dropped", true, false, fresh},
                                         {"done", false, true, done},
                                         {"failed", false, false, failed}};
  const Json j = serve::experimenter_status({1, 10, 0}, rows);
  EXPECT_EQ(j["targets"], Json::parse(R"({"practice":1,"episodes":10,"minutes":null})"));
  EXPECT_EQ(j["counts"], Json::parse(R"({"participants":5,"connected":2,"done":1})"));
  ASSERT_EQ(j["participants"].size(), 5u);
  // Never connected: listed, with no figures.
  const Json& absent = j["participants"][0];
  EXPECT_EQ(absent["id"], "absent");
  EXPECT_FALSE(absent["connected"]);
  EXPECT_FALSE(absent["joined"]);
  EXPECT_TRUE(absent["phase"].is_null());
  EXPECT_TRUE(absent["episodes"].is_null());
  // Playing: every figure, rounded for the page.
  const Json& p = j["participants"][1];
  EXPECT_TRUE(p["connected"]);
  EXPECT_EQ(p["phase"], "timed");
  EXPECT_EQ(p["episodes"], 2);
  EXPECT_DOUBLE_EQ(p["minutes"].get<double>(), 1.23);
  EXPECT_DOUBLE_EQ(p["last_input_s"].get<double>(), 3.0);
  EXPECT_EQ(p["late_steps"], 1);
  EXPECT_DOUBLE_EQ(p["last_late_ms"].get<double>(), 2.3);
  EXPECT_DOUBLE_EQ(p["max_late_ms"].get<double>(), 260.0);
  EXPECT_FALSE(p.contains("failure"));
  // Joined, then gone: their phase stays; no input or step yet is null, not 0.
  const Json& dropped = j["participants"][2];
  EXPECT_FALSE(dropped["connected"]);
  EXPECT_TRUE(dropped["joined"]);
  EXPECT_EQ(dropped["phase"], "break");
  EXPECT_TRUE(dropped["last_input_s"].is_null());
  EXPECT_TRUE(dropped["max_late_ms"].is_null());
  EXPECT_FALSE(j["participants"][3]["listed"]);
  EXPECT_EQ(j["participants"][4]["failure"], "No space left on device");
  // A minutes target replaces the episodes one.
  const Json timed = serve::experimenter_status({0, 10, 40}, {});
  EXPECT_EQ(timed["targets"], Json::parse(R"({"practice":0,"episodes":null,"minutes":40.0})"));
  EXPECT_EQ(timed["participants"], Json::array());
}

// A session's messages, kept for the test to wait on (the Outbox seam).
struct FakeOutbox : serve::Outbox {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<Json> phases;
  void text(const std::string& json) override {
    const Json j = Json::parse(json);
    std::lock_guard<std::mutex> lock(mutex);
    if (j["type"] == "phase") phases.push_back(j);
    cv.notify_all();
  }
  bool frame(const std::string&) override { return true; }
  size_t next = 0;
  // Waits for a phase message of this phase after the last one waited for.
  void wait_phase(const std::string& phase) {
    std::unique_lock<std::mutex> lock(mutex);
    const bool seen = cv.wait_for(lock, 30s, [&] {
      for (; next < phases.size(); ++next)
        if (phases[next]["phase"] == phase) return true;
      return false;
    });
    ASSERT_TRUE(seen) << "no phase " << phase;
    ++next;
  }
};

TEST(GuideServeExperimenter, ASessionReportsItsPhaseEpisodesInputAndLateness) {
  const auto dir = test_scratch_folder("hns_serve_") / "status";
  std::filesystem::create_directories(dir);
  Config cfg = small_config();
  cfg.guide.time_scale = 1;  // 200 ms steps: a loaded machine's jitter is far below one
  serve::Protocol protocol{dir.string(), 1, 0, false};
  serve::ParticipantSession session(cfg, protocol, "a", {});
  auto outbox = std::make_shared<FakeOutbox>();
  session.attach(outbox);
  outbox->wait_phase("break");
  EXPECT_EQ(session.status().input_age_s, -1);
  // The practice episode, counted as practice.
  session.receive(R"({"type":"start"})");
  outbox->wait_phase("practice");
  EXPECT_GE(session.status().input_age_s, 0);
  outbox->wait_phase("break");
  EXPECT_EQ(session.status().practice_episodes, 1);
  EXPECT_EQ(session.status().episodes, 0);
  // The timed episode, with a 2 s pause in it: the clock stops, no step is late for it
  // (without that, lateness would be the pause's 2000 ms).
  session.receive(R"({"type":"start"})");
  outbox->wait_phase("timed");
  std::this_thread::sleep_for(400ms);
  session.receive(R"({"type":"key","key":32})");
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(session.status().phase, "timed");
  EXPECT_GE(session.status().input_age_s, 1.5);
  session.receive(R"({"type":"key","key":32})");
  outbox->wait_phase("done");
  const SessionStatus s = session.status();
  EXPECT_EQ(s.phase, "done");
  EXPECT_EQ(s.episodes, 1);
  EXPECT_GT(s.minutes, 0);
  EXPECT_GE(s.stats.steps, 15);
  EXPECT_LT(s.stats.max_late_ms, 1500) << "the pause counted as lateness";
}

TEST(GuideServeExperimenter, ThePageTakesItsOwnTokenAndListsTheStudy) {
  const auto dir = test_scratch_folder("hns_serve_") / "experimenter";
  std::filesystem::create_directories(dir);
  ServeOptions o = options(dir.string());
  o.experimenter_token = "exp3r";
  o.participants = {"a", "b", "c"};
  Running r(small_config(), o);
  const std::string key = r.server.enrol("a");
  // The participants' token, a wrong one or none open neither the page nor its JSON;
  // the experimenter's opens no participant's page nor session.
  for (const std::string path : {"/experimenter", "/experimenter.json"})
    for (const std::string query : {"?token=t0ken", "?token=wrong", "", "?token=", "?token=exp3r!"})
      EXPECT_EQ(http_get(r.port, path + query).first, 403) << path << query;
  EXPECT_EQ(http_get(r.port, "/?token=exp3r&participant=a").first, 403);
  EXPECT_THROW(Participant(r.port, "/ws?token=exp3r&participant=a&key=" + key), std::runtime_error);
  const auto [status, page] = http_get(r.port, "/experimenter?token=exp3r");
  EXPECT_EQ(status, 200);
  EXPECT_NE(page.find("experimenter.json"), std::string::npos);
  // Only the listed ids join, each with their key; none of the refusals joined anyone.
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken&participant=z"), std::runtime_error);
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken&participant=a"), std::runtime_error);
  Json s = study(r.port);
  EXPECT_EQ(s["counts"], Json::parse(R"({"participants":3,"connected":0,"done":0})"));
  ASSERT_EQ(s["participants"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s["participants"][i]["id"], std::string(1, "abc"[i]));
    EXPECT_FALSE(s["participants"][i]["joined"]);
  }
  EXPECT_EQ(s["targets"]["episodes"], 1);
  // a through a session: connected at their break, playing, done with one episode, gone.
  {
    Participant a(r.port, "/ws?token=t0ken&participant=a&key=" + key);
    a.wait("phase", "break");
    Json row = wait_row(r.port, "a", [](const Json& p) { return p["connected"] == true && p["phase"] == "break"; });
    EXPECT_EQ(row["episodes"], 0);
    EXPECT_TRUE(row["last_input_s"].is_null());
    // Paused (Space) while the row is read: the episode waits for it.
    a.client->send(R"({"type":"start"})");
    a.wait("phase", "timed");
    while (a.wait("status")["step"] < 2) {
    }
    a.client->send(R"({"type":"key","key":32,"seq":1})");
    a.wait("applied");
    row = wait_row(r.port, "a", [](const Json& p) { return p["phase"] == "timed" && p["steps"] > 0; });
    EXPECT_GE(row["last_input_s"].get<double>(), 0);
    EXPECT_FALSE(row["last_late_ms"].is_null());
    a.client->send(R"({"type":"key","key":32,"seq":2})");
    a.wait("phase", "done");
    row = wait_row(r.port, "a", [](const Json& p) { return p["phase"] == "done"; });
    EXPECT_EQ(row["episodes"], 1);
    EXPECT_GT(row["minutes"].get<double>(), 0);
    EXPECT_FALSE(row_of(study(r.port), "b")["connected"]);
    EXPECT_EQ(study(r.port)["counts"]["done"], 1);
  }
  wait_row(r.port, "a", [](const Json& p) { return p["connected"] == false && p["phase"] == "done"; });
}

TEST(GuideServeExperimenter, AListOfIdsIsCheckedAndTheTwoTokensDiffer) {
  EXPECT_EQ(participant_list_problem({"alice", "bob-2", "c_3"}, 32), "");
  EXPECT_NE(participant_list_problem({"alice", "al ice"}, 32).find("'al ice' is not a participant id"),
            std::string::npos);
  EXPECT_NE(participant_list_problem({"alice", ""}, 32), "");
  EXPECT_NE(participant_list_problem({"a", "a"}, 32).find("named twice"), std::string::npos);
  EXPECT_NE(participant_list_problem({"a", "b"}, 1).find("--max-participants"), std::string::npos);
  ServeOptions o = options(test_scratch_folder("hns_serve_").string());
  o.experimenter_token = o.token;
  EXPECT_THROW(serve::GuideServer(small_config(), o, {}), std::invalid_argument);
  o.experimenter_token.clear();
  const serve::GuideServer random(small_config(), o, {});
  EXPECT_EQ(random.experimenter_token().size(), 32u);
  EXPECT_NE(random.experimenter_token(), random.token());
}

}  // namespace
}  // namespace hns
