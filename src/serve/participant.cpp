#include "participant.hpp"

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hns/eval/collect.hpp"
#include "hns/guide/record.hpp"
#include "hns/guide/view.hpp"
#include "hns/sim/rng.hpp"
#include "hns/util/hash.hpp"

namespace hns::serve {

namespace {
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;
constexpr size_t kMaxMessageBytes = 512;
constexpr size_t kMaxInbox = 64;                          // inputs waiting for the session thread
constexpr uint64_t kPracticeTag = 0x5052414354494345ull;  // "PRACTICE"

// One page message as a session message; throws std::invalid_argument naming what is wrong.
template <class Message>
Message parse_message(const std::string& text) {
  if (text.size() > kMaxMessageBytes)
    throw std::invalid_argument("message over " + std::to_string(kMaxMessageBytes) + " bytes");
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::invalid_argument("not a JSON object");
  if (!j.contains("type") || !j["type"].is_string()) throw std::invalid_argument("no \"type\"");
  const auto integer = [&](const char* key, long long lo, long long hi) -> int {
    if (!j.contains(key) || !j[key].is_number_integer())
      throw std::invalid_argument(std::string("no integer \"") + key + "\"");
    const long long v = j[key].get<long long>();
    if (v < lo || v > hi) throw std::invalid_argument(std::string("\"") + key + "\" out of range");
    return static_cast<int>(v);
  };
  Message m;
  if (j.contains("seq")) {
    if (!j["seq"].is_number_integer()) throw std::invalid_argument("\"seq\" is not an integer");
    m.seq = j["seq"].get<long long>();
  }
  const std::string type = j["type"];
  if (type == "start") {
    m.start = true;
  } else if (type == "key") {
    m.input = {GuideInput::Kind::Key, integer("key", 0, 255), 0, 0};
  } else if (type == "click") {
    const int button = integer("button", 0, 2);
    if (button == 1) throw std::invalid_argument("\"button\" 1 (middle) does nothing");
    m.input = {button == 0 ? GuideInput::Kind::LeftClick : GuideInput::Kind::RightClick, 0,
               integer("x", -100000, 100000), integer("y", -100000, 100000)};
  } else {
    throw std::invalid_argument("unknown type \"" + type + "\"");
  }
  return m;
}

std::string png_of(const cv::Mat& bgr) {
  std::vector<uint8_t> bytes;
  cv::imencode(".png", bgr, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// Every HDF5 call of every session under one lock: Debian's HDF5 is not thread-safe.
std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

// A participant file's episodes and the session minutes of its last one (0 when none).
struct FileSummary {
  int episodes = 0;
  double minutes = 0;
};
FileSummary summary_of(const std::string& path) {
  FileSummary out;
  if (!std::filesystem::exists(path)) return out;
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  const DatasetReader reader(path);
  for (const std::string& name : reader.episodes())
    out.minutes = std::max(out.minutes, reader.read(name).session_minutes);
  out.episodes = static_cast<int>(reader.episodes().size());
  return out;
}

double milliseconds(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
}  // namespace

// A participant's file: continued when it exists (unless overwrite), else new.
SharedWriter::SharedWriter(const std::string& path, const std::string& config_yaml, bool overwrite) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  if (!overwrite && std::filesystem::exists(path))
    writer_.emplace(DatasetWriter::resume(path, config_yaml));
  else
    writer_.emplace(DatasetWriter::create(path, config_yaml));
}
SharedWriter::~SharedWriter() {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  writer_.reset();
}
int SharedWriter::complete_count() const {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  return writer_->complete_count();
}
void SharedWriter::write(const EpisodeRecord& record) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  writer_->write(record);
}
void SharedWriter::close() {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  writer_->close();
}

bool valid_participant(const std::string& id) {
  if (id.empty() || id.size() > 40) return false;
  for (char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

uint64_t participant_seed(uint64_t guide_seed, const std::string& id) { return derive_seed(guide_seed, fnv1a(id)); }

ParticipantSession::ParticipantSession(const Config& cfg, const Protocol& protocol, const std::string& id,
                                       DeciderFactory teammates)
    : cfg_(cfg),
      protocol_(protocol),
      id_(id),
      teammates_(std::move(teammates)),
      seed_(participant_seed(setting_run_seed(cfg.guide.seed, cfg.guide.setting), id)) {
  thread_ = std::thread([this] { run(); });
}

ParticipantSession::~ParticipantSession() { stop(); }

void ParticipantSession::attach(std::shared_ptr<Outbox> outbox) {
  std::lock_guard<std::mutex> lock(mutex_);
  outbox_ = std::move(outbox);
  ++connection_;
  inbox_.clear();
  // A reconnection sees where its session stands.
  Json j{{"type", "phase"}, {"phase", phase_}, {"text", phase_text_}, {"participant", id_}};
  outbox_->text(j.dump());
  wake_.notify_all();
}

void ParticipantSession::detach() {
  std::lock_guard<std::mutex> lock(mutex_);
  outbox_.reset();
  ++connection_;
  wake_.notify_all();
}

bool ParticipantSession::attached() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outbox_ != nullptr;
}

void ParticipantSession::receive(const std::string& text) {
  try {
    Message m = parse_message<Message>(text);
    std::lock_guard<std::mutex> lock(mutex_);
    if (inbox_.size() >= kMaxInbox) throw std::invalid_argument("too many inputs at once: this one is dropped");
    inbox_.push_back(m);
    last_input_ = Clock::now();
    wake_.notify_all();
  } catch (const std::invalid_argument& e) {
    send(Json{{"type", "error"}, {"error", e.what()}}.dump());
  }
}

void ParticipantSession::request_stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = true;
  wake_.notify_all();
}

void ParticipantSession::stop() {
  request_stop();
  if (thread_.joinable()) thread_.join();
}

SessionStats ParticipantSession::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

SessionStatus ParticipantSession::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SessionStatus s;
  s.phase = phase_;
  s.practice_episodes = practiced_;
  s.episodes = recorded_;
  s.minutes = stats_.minutes;
  if (last_input_) s.input_age_s = std::chrono::duration<double>(Clock::now() - *last_input_).count();
  s.stats = stats_;
  s.stats.failure = failure_;
  return s;
}

std::string ParticipantSession::failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failure_;
}

void ParticipantSession::send(const std::string& json) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (outbox_) outbox_->text(json);
}

void ParticipantSession::send_phase(const std::string& phase, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = phase;
  phase_text_ = text;
  if (outbox_) outbox_->text(Json{{"type", "phase"}, {"phase", phase}, {"text", text}, {"participant", id_}}.dump());
}

void ParticipantSession::run() {
  try {
    run_protocol();
  } catch (const std::exception& e) {
    // A write that failed (a full disk): the episodes before it are kept; the page says so.
    std::lock_guard<std::mutex> lock(mutex_);
    failure_ = std::string(e.what());
    phase_ = "failed";
    phase_text_ = "The session stopped: " + failure_ + ". Tell the experimenter.";
    if (outbox_)
      outbox_->text(Json{{"type", "phase"}, {"phase", phase_}, {"text", phase_text_}}.dump(
          -1, ' ', false, Json::error_handler_t::replace));
  }
}

// Waits until the participant, connected, presses Start; false when the server stops.
bool ParticipantSession::wait_for_start(const std::string& phase, const std::string& text) {
  send_phase(phase, text);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (stopping_) return false;
    while (!inbox_.empty()) {
      const Message m = inbox_.front();
      inbox_.pop_front();
      if (m.start && outbox_) return true;
    }
    wake_.wait(lock);
  }
}

void ParticipantSession::run_protocol() {
  const std::filesystem::path dir(protocol_.out_dir);
  const std::string final_path = (dir / (id_ + ".h5")).string(), partial_path = final_path + ".partial";
  const std::string practice_path = (dir / (id_ + ".practice.h5")).string();
  const std::string config_yaml = to_yaml(cfg_);
  // A finished participant's file is whole: they only see the done page (the experimenter its figures).
  if (!protocol_.overwrite && std::filesystem::exists(final_path)) {
    const FileSummary done = summary_of(final_path);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      recorded_ = done.episodes;
      stats_.minutes = done.minutes;
    }
    send_phase("done", "Your session is complete. Thank you!");
    return;
  }
  controls_ = std::make_unique<GuideControls>(GuideControls::of(cfg_));
  if (protocol_.practice > 0) {
    SharedWriter practice(practice_path, config_yaml, protocol_.overwrite);
    for (int i = count_episodes(practice, practiced_); i < protocol_.practice; ++i) {
      const std::string text = "Practice episode " + std::to_string(i + 1) + " of " +
                               std::to_string(protocol_.practice) +
                               " (not recorded as guidance). Press Start when ready.";
      if (!wait_for_start("break", text)) return;
      const Outcome outcome = play(practice, i, derive_seed(seed_, kPracticeTag), true);
      count_episodes(practice, practiced_);
      if (outcome == Outcome::Lost && stopping_) return;
    }
    practice.close();
  }
  double minutes = protocol_.overwrite ? 0 : summary_of(partial_path).minutes;
  SharedWriter writer(partial_path, config_yaml, protocol_.overwrite);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.minutes = minutes;
  }
  const auto more = [&](int index) {
    return protocol_.minutes > 0 ? minutes < protocol_.minutes : index < cfg_.guide.episodes;
  };
  for (int index = count_episodes(writer, recorded_); more(index); index = count_episodes(writer, recorded_)) {
    char text[200];
    if (protocol_.minutes > 0)
      std::snprintf(text, sizeof text,
                    "Episode %d. %.1f of %.0f minutes played. Take a break if you like; press Start when ready.",
                    index + 1, minutes, protocol_.minutes);
    else
      std::snprintf(text, sizeof text, "Episode %d of %d. Take a break if you like; press Start when ready.", index + 1,
                    cfg_.guide.episodes);
    if (!wait_for_start("break", text)) return;
    play(writer, index, seed_, false);
    std::lock_guard<std::mutex> lock(mutex_);
    minutes = stats_.minutes;
    if (stopping_) return;
  }
  writer.close();
  std::filesystem::rename(partial_path, final_path);
  send_phase("done", "Your session is complete. Thank you!");
}

bool ParticipantSession::should_leave() const { return stopping_ || !outbox_; }

// A file's episode count, kept (in `into`) for the experimenter's page.
int ParticipantSession::count_episodes(const SharedWriter& writer, int& into) {
  const int n = writer.complete_count();
  std::lock_guard<std::mutex> lock(mutex_);
  into = n;
  return n;
}

// How late this decision step started against its slot; over one step late, it is a late step.
void ParticipantSession::note_lateness(Clock::duration late) {
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.last_late_ms = std::max(0.0, milliseconds(late));
  stats_.max_late_ms = std::max(stats_.max_late_ms, stats_.last_late_ms);
}

ParticipantSession::Outcome ParticipantSession::play(SharedWriter& writer, int index, uint64_t run_seed,
                                                     bool practice) {
  const Setting setting = cfg_.guide.setting;
  Episode episode(cfg_.sim, setting, episode_seed(SeedPurpose::Human, run_seed, index), index);
  std::unique_ptr<Decider> mates = teammates_ ? teammates_(episode) : nullptr;
  GuideSession guide(episode);
  GuideView view(cfg_);
  view.controls() = *controls_;  // the view toggles carry over from episode to episode, as in the window
  view.begin_episode(episode);
  const std::string name = episode_name(setting, index);
  send_phase(practice ? "practice" : "timed", name);
  const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
      cfg_.sim.time.decision_every / double(cfg_.sim.time.physics_hz) / cfg_.guide.time_scale));
  long connection;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    connection = connection_;
  }
  const auto started = Clock::now();
  auto slot_end = started, paused_at = started;
  Outcome outcome = Outcome::Finished;
  // Sends this step's frame and status line.
  const auto show = [&] {
    const std::string png = png_of(view.image(episode, guide));
    const Json status{{"type", "status"}, {"text", view.status(episode, guide)}, {"step", episode.decision_step()},
                      {"episode", name},  {"selected", guide.selected()},        {"paused", view.controls().paused()}};
    std::lock_guard<std::mutex> lock(mutex_);
    if (!outbox_) return;
    outbox_->text(status.dump());
    ++stats_.frames;
    if (!outbox_->frame(png)) ++stats_.dropped_frames;
  };
  while (!episode.done() && outcome == Outcome::Finished) {
    episode.begin_decision_step();
    view.update(episode);
    show();
    // Real time: each decision step owns one slot; a slot that starts over a step late
    // is a step the participant did not get in time.
    const auto now = Clock::now();
    note_lateness(now - slot_end);
    if (now > slot_end + step) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.late_steps;
      slot_end = now;
    }
    slot_end += step;
    // Inputs until the slot ends (or for as long as paused), each applied at once.
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (stopping_ || connection != connection_) {
        outcome = Outcome::Lost;
        break;
      }
      if (!inbox_.empty()) {
        const Message m = inbox_.front();
        inbox_.pop_front();
        if (m.start) continue;
        lock.unlock();
        const bool was_paused = view.controls().paused();
        const bool go_on = view.controls().apply(guide, m.input, episode.decision_step());
        // A pause stops the clock: the slot resumes with the time it had left (no late step).
        if (!was_paused && view.controls().paused()) paused_at = Clock::now();
        if (was_paused && !view.controls().paused()) slot_end += Clock::now() - paused_at;
        if (m.seq >= 0) send(Json{{"type", "applied"}, {"seq", m.seq}, {"step", episode.decision_step()}}.dump());
        if (!go_on) outcome = Outcome::Stopped;
        lock.lock();
        // The view once the inputs that came together are applied (a flood renders once).
        if (inbox_.empty() && outcome == Outcome::Finished) {
          lock.unlock();
          show();
          lock.lock();
        }
        if (outcome != Outcome::Finished) break;
        continue;
      }
      if (!view.controls().paused() && Clock::now() >= slot_end) break;
      if (view.controls().paused())
        wake_.wait(lock);
      else
        wake_.wait_until(lock, slot_end);
    }
    ++stats_.steps;
    lock.unlock();
    if (outcome != Outcome::Finished) break;
    if (mates) mates->decide(episode);
    episode.run_decision_step();
  }
  // The record as the window writes it (truncated when stopped or lost mid-episode).
  EpisodeRecord record = episode.finish();
  record.truncated = outcome != Outcome::Finished;
  record.operator_inputs = view.controls().take_log();
  *controls_ = view.controls();
  const double dt = cfg_.sim.time.decision_every / static_cast<double>(cfg_.sim.time.physics_hz);
  add_guidance_stats(record, guide.interventions(), cfg_.guide.time_scale, dt);
  record.participant = id_;
  const double played = std::chrono::duration<double>(Clock::now() - started).count() / 60.0;
  double total;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!practice) stats_.minutes += played;
    total = stats_.minutes;
  }
  record.session_minutes = practice ? played : total;
  if (!(record.truncated && record.num_steps == 0)) {
    writer.write(record);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!practice) ++stats_.episodes;
  }
  return outcome;
}

}  // namespace hns::serve
