#pragma once
// One participant of a browser study: their protocol (welcome, practice block,
// timed block with breaks between episodes, done), their episodes in real time on
// their own thread, their D_human file. Everything they do acts through the
// GuideControls the window uses, so a session records what the window would.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "hns/config/config.hpp"
#include "hns/data/dataset.hpp"
#include "hns/guide/controls.hpp"
#include "hns/policy/episode.hpp"

namespace hns::serve {

// Where a session's messages go: the participant's connection (or a test's).
class Outbox {
 public:
  virtual ~Outbox() = default;
  virtual void text(const std::string& json) = 0;
  // A PNG frame; false when dropped (the connection is too far behind).
  virtual bool frame(const std::string& png) = 0;
};

struct Protocol {
  std::string out_dir;
  int practice = 0;        // practice episodes, recorded to OUT/<id>.practice.h5 (never D_human)
  double minutes = 0;      // timed block: episodes until this many minutes of play; 0: guide.episodes episodes
  bool overwrite = false;  // a participant's old files are replaced, not continued
};

// A DatasetWriter whose every call holds the sessions' one HDF5 lock.
class SharedWriter {
 public:
  SharedWriter(const std::string& path, const std::string& config_yaml, bool overwrite);
  ~SharedWriter();
  int complete_count() const;
  void write(const EpisodeRecord& record);
  void close();

 private:
  std::optional<DatasetWriter> writer_;
};

struct SessionStats {
  long steps = 0, late_steps = 0;  // decision steps, and those that started over one step late
  // How late decision steps started against their real-time slot (ms; a pause is not lateness).
  double last_late_ms = 0, max_late_ms = 0;
  long frames = 0, dropped_frames = 0;
  int episodes = 0;
  double minutes = 0;
  std::string failure;
};

// Where a session stands, for the experimenter's page (experimenter.hpp).
struct SessionStatus {
  std::string phase;          // welcome, break, practice, timed, done or failed
  int practice_episodes = 0;  // in OUT/ID.practice.h5
  int episodes = 0;           // timed-block episodes in their file, earlier runs' included
  double minutes = 0;         // minutes of timed play in their file
  double input_age_s = -1;    // seconds since their last message (Start, a key, a click); -1: none yet
  SessionStats stats;
};

// A participant id: 1-40 of [A-Za-z0-9_-] (it names their files).
bool valid_participant(const std::string& id);
// The participant's run seed: guide.seed and the id (FNV-1a), so each id has its own arenas.
uint64_t participant_seed(uint64_t guide_seed, const std::string& id);

class ParticipantSession {
 public:
  ParticipantSession(const Config& cfg, const Protocol& protocol, const std::string& id, DeciderFactory teammates);
  ~ParticipantSession();

  // A (re)connection: the session's messages go there from now on.
  void attach(std::shared_ptr<Outbox> outbox);
  // The connection went away: the episode in progress is kept, truncated.
  void detach();
  bool attached() const;
  // One message of the page (JSON). A malformed one gets an error reply and changes nothing.
  void receive(const std::string& text);
  // Server shutdown: the episode in progress is kept, truncated; request_stop() asks
  // without waiting (every session at once), stop() also joins the thread.
  void request_stop();
  void stop();
  SessionStats stats() const;
  SessionStatus status() const;
  // The session's error (a write that failed), empty while none.
  std::string failure() const;

 private:
  enum class Outcome { Finished, Stopped, Lost };
  struct Message {
    bool start = false;
    GuideInput input;
    long long seq = -1;
  };
  void run();
  void run_protocol();
  bool wait_for_start(const std::string& phase, const std::string& text);
  Outcome play(SharedWriter& writer, int index, uint64_t run_seed, bool practice);
  void send(const std::string& json);
  void send_phase(const std::string& phase, const std::string& text);
  bool should_leave() const;  // stop or disconnection, under mutex_
  int count_episodes(const SharedWriter& writer, int& into);
  void note_lateness(std::chrono::steady_clock::duration late);

  Config cfg_;
  Protocol protocol_;
  std::string id_;
  DeciderFactory teammates_;
  uint64_t seed_;
  std::unique_ptr<GuideControls> controls_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::shared_ptr<Outbox> outbox_;
  std::deque<Message> inbox_;
  long connection_ = 0;  // counts attachments: an episode is lost when it changes
  std::atomic<bool> stopping_{false};
  SessionStats stats_;
  int practiced_ = 0, recorded_ = 0;  // episodes in their practice and timed-block files
  std::optional<std::chrono::steady_clock::time_point> last_input_;
  std::string phase_ = "welcome", phase_text_, failure_;
  std::thread thread_;
};

}  // namespace hns::serve
