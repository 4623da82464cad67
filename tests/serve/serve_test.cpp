// hns guide --serve without a browser: real sockets, websocketpp clients. The page's
// messages are checked (a malformed or oversized one changes nothing), the token and
// the participant id gate every connection, and two participants at once write two
// files with nothing mixed.
#include <gtest/gtest.h>

#include <filesystem>

#include "../scratch.hpp"
#include "hns/data/dataset.hpp"
#include "serve_helpers.hpp"

namespace hns {
namespace {

using namespace serve_test;

TEST(GuideServe, TheTokenAndTheParticipantIdGateEveryConnection) {
  const auto dir = test_scratch_folder("hns_serve_") / "gate";
  std::filesystem::create_directories(dir);
  Running r(small_config(), options(dir.string()));
  EXPECT_THROW(Participant(r.port, "/ws?token=wrong&participant=a"), std::runtime_error);
  EXPECT_THROW(Participant(r.port, "/ws?participant=a"), std::runtime_error);
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken&participant=../etc"), std::runtime_error);
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken"), std::runtime_error);
  Participant a(r.port, "/ws?token=t0ken&participant=a");
  a.wait("phase", "break");
  // One connection per participant: a second tab of "a" is refused.
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken&participant=a"), std::runtime_error);
}

TEST(GuideServe, AMalformedMessageGetsAnErrorAndChangesNothing) {
  const auto dir = test_scratch_folder("hns_serve_") / "malformed";
  std::filesystem::create_directories(dir);
  Running r(small_config(), options(dir.string()));
  Participant a(r.port, "/ws?token=t0ken&participant=a");
  a.wait("phase", "break");
  for (const std::string& bad :
       std::vector<std::string>{"not json", R"({"type":"click","button":0,"x":"1","y":2})", R"({"type":"fly"})",
                                R"({"type":"key","key":9999})", R"([1,2])", std::string(600, ' ') + "{}"}) {
    a.client->send(bad);
    EXPECT_FALSE(a.wait("error")["error"].get<std::string>().empty()) << bad;
  }
  // Still at its break: nothing started, nothing written.
  a.client->send(R"({"type":"start"})");
  a.wait("phase", "timed");
  a.wait("phase", "done");
  DatasetReader reader((dir / "a.h5").string());
  ASSERT_EQ(reader.episodes().size(), 1u);
  EXPECT_TRUE(reader.read(0).operator_inputs.empty());
}

TEST(GuideServe, TwoParticipantsAtOnceWriteTwoFilesWithNothingMixed) {
  const auto dir = test_scratch_folder("hns_serve_") / "two";
  std::filesystem::create_directories(dir);
  Running r(small_config(), options(dir.string()));
  Participant a(r.port, "/ws?token=t0ken&participant=a"), b(r.port, "/ws?token=t0ken&participant=b");
  a.wait("phase", "break");
  b.wait("phase", "break");
  a.client->send(R"({"type":"start"})");
  b.client->send(R"({"type":"start"})");
  a.wait("phase", "timed");
  b.wait("phase", "timed");
  a.client->send(R"({"type":"key","key":49,"seq":1})");
  a.client->send(R"({"type":"click","button":0,"x":64,"y":64,"seq":2})");
  b.client->send(R"({"type":"key","key":50,"seq":1})");
  b.client->send(R"({"type":"click","button":0,"x":10,"y":100,"seq":2})");
  EXPECT_EQ(a.wait("applied")["seq"], 1);
  a.wait("phase", "done");
  b.wait("phase", "done");
  const EpisodeRecord ra = DatasetReader((dir / "a.h5").string()).read(0);
  const EpisodeRecord rb = DatasetReader((dir / "b.h5").string()).read(0);
  EXPECT_EQ(ra.participant, "a");
  EXPECT_EQ(rb.participant, "b");
  EXPECT_NE(ra.seed, rb.seed);
  ASSERT_EQ(ra.operator_inputs.size(), 10u);
  ASSERT_EQ(rb.operator_inputs.size(), 10u);
  EXPECT_EQ(ra.operator_inputs[2], 49);
  EXPECT_EQ(rb.operator_inputs[2], 50);
  EXPECT_EQ(ra.operator_inputs[8], 64);
  EXPECT_EQ(rb.operator_inputs[8], 10);
  // Seeker 1 of a and seeker 2 of b were the ones under control.
  bool a_first = false, b_second = false;
  for (int t = 0; t < ra.num_steps; ++t) a_first |= ra.controller_at(t, 0) == 1 && ra.controller_at(t, 1) != 1;
  for (int t = 0; t < rb.num_steps; ++t) b_second |= rb.controller_at(t, 1) == 1 && rb.controller_at(t, 0) != 1;
  EXPECT_TRUE(a_first);
  EXPECT_TRUE(b_second);
}

TEST(GuideServe, AReconnectionContinuesTheParticipantsOwnFile) {
  const auto dir = test_scratch_folder("hns_serve_") / "again";
  std::filesystem::create_directories(dir);
  Config cfg = small_config();
  cfg.guide.episodes = 2;
  Running r(cfg, options(dir.string()));
  std::string key;
  {
    Participant a(r.port, "/ws?token=t0ken&participant=a");
    key = a.wait("key")["key"];
    a.wait("phase", "break");
    a.client->send(R"({"type":"start"})");
    while (a.wait("status")["step"] < 3) {
    }  // a few steps played: then the connection is lost
  }
  std::this_thread::sleep_for(200ms);
  // The id alone no longer reaches the session: its key does.
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken&participant=a"), std::runtime_error);
  EXPECT_THROW(Participant(r.port, "/ws?token=t0ken&participant=a&key=" + std::string(32, '0')), std::runtime_error);
  Participant a(r.port, "/ws?token=t0ken&participant=a&key=" + key);
  a.wait("phase", "break");
  a.client->send(R"({"type":"start"})");
  a.wait("phase", "done");
  DatasetReader reader((dir / "a.h5").string());
  ASSERT_EQ(reader.episodes().size(), 2u);
  EXPECT_TRUE(reader.read(0).truncated);
  EXPECT_FALSE(reader.read(1).truncated);
  EXPECT_LE(reader.read(0).session_minutes, reader.read(1).session_minutes);
}

}  // namespace
}  // namespace hns
