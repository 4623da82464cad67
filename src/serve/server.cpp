#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "experimenter.hpp"
#include "guide_server.hpp"
#include "hns/guide/controls.hpp"
#include "hns/guide/record.hpp"
#include "hns/serve/serve.hpp"
#include "hns/util/files.hpp"
#include "participant.hpp"
#include "transport.hpp"

namespace hns::serve {

const char* page_html();

namespace {

// The query of "/path?a=1&b=2" as a map; the path in `path`. Only the characters
// tokens and ids use are taken: anything else leaves the value empty.
std::map<std::string, std::string> parse_query(const std::string& resource, std::string& path) {
  const size_t q = resource.find('?');
  path = resource.substr(0, q);
  std::map<std::string, std::string> out;
  if (q == std::string::npos) return out;
  std::string rest = resource.substr(q + 1);
  size_t start = 0;
  while (start <= rest.size()) {
    const size_t amp = std::min(rest.find('&', start), rest.size());
    const std::string pair = rest.substr(start, amp - start);
    const size_t eq = pair.find('=');
    if (eq != std::string::npos) {
      const std::string value = pair.substr(eq + 1);
      out[pair.substr(0, eq)] = valid_participant(value) ? value : "";
    }
    start = amp + 1;
  }
  return out;
}

// A random access token: 128 bits of the kernel's randomness, hex (a secret, not a
// result: it never enters a file).
std::string random_token() {
  std::ifstream urandom("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!urandom.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw std::runtime_error("--serve: cannot read /dev/urandom for the access token (give one with --token)");
  std::string hex;
  char two[3];
  for (unsigned char b : bytes) {
    std::snprintf(two, sizeof two, "%02x", b);
    hex += two;
  }
  return hex;
}

// The page, with the legend and the view's size filled in.
std::string page(const Config& cfg) {
  nlohmann::json config{{"view", cfg.observation.size * cfg.guide.view_scale},
                        {"display_scale", std::max(1, 480 / (cfg.observation.size * cfg.guide.view_scale))},
                        {"legend", nlohmann::json::array()}};
  for (const auto& [keys, what] : guide_legend()) config["legend"].push_back({keys, what});
  std::string html = page_html();
  const std::string marker = "/*HNS_CONFIG*/{}";
  html.replace(html.find(marker), marker.size(), config.dump());
  return html;
}

class ConnectionOutbox : public Outbox {
 public:
  ConnectionOutbox(Transport& transport, ConnectionId id) : transport_(transport), id_(id) {}
  void text(const std::string& json) override { transport_.send_text(id_, json); }
  bool frame(const std::string& png) override { return transport_.send_binary(id_, png); }

 private:
  Transport& transport_;
  ConnectionId id_;
};

}  // namespace

// The participants of one server and the connection each is on.
struct GuideServer::Impl {
  Config cfg;
  ServeOptions options;
  DeciderFactory teammates;
  std::string token, experimenter_token;
  std::unique_ptr<Transport> transport;
  std::map<std::string, std::unique_ptr<ParticipantSession>> participants;
  std::map<ConnectionId, std::string> connected;  // connection -> participant
  std::map<std::string, ConnectionId> current;    // participant -> the connection their session is on
  // Each participant's own key, made at their first connection and kept in OUT/ID.key:
  // the shared token lets a browser in, the key alone reaches that participant's session.
  std::map<std::string, std::string> keys;

  std::string key_file(const std::string& id) const {
    return (std::filesystem::path(options.out_dir) / (id + ".key")).string();
  }
  // The participant's key, from memory or their key file; empty before their first connection.
  std::string key_of(const std::string& id) {
    auto it = keys.find(id);
    if (it != keys.end()) return it->second;
    std::ifstream in(key_file(id));
    std::string key;
    if (in >> key && !options.overwrite) keys[id] = key;
    return keys.count(id) ? key : "";
  }
  // The participant's key, made (and kept in OUT/ID.key) where they have none yet.
  std::string key_for(const std::string& id) {
    std::string key = key_of(id);
    if (!key.empty()) return key;
    key = random_token();
    write_file_atomically(key_file(id), key + "\n");
    keys[id] = key;
    return key;
  }
  bool listed(const std::string& id) const {
    return std::find(options.participants.begin(), options.participants.end(), id) != options.participants.end();
  }

  // Every listed participant (in the list's order), then any other who joined.
  nlohmann::json study_status() const {
    std::vector<ParticipantRow> rows;
    const auto row = [&](const std::string& id) {
      ParticipantRow r{id, listed(id), current.count(id) > 0, std::nullopt};
      auto it = participants.find(id);
      if (it != participants.end()) r.session = it->second->status();
      rows.push_back(r);
    };
    for (const std::string& id : options.participants) row(id);
    for (const auto& [id, session] : participants)
      if (!listed(id)) row(id);
    const StudyTargets targets{options.practice, cfg.guide.episodes, options.minutes};
    return experimenter_status(targets, rows);
  }

  // The experimenter's page and JSON take their own token alone (a participant's is refused).
  HttpReply experimenter(const std::string& path, const std::string& given) const {
    if (given != experimenter_token)
      return {403, "text/plain", "the experimenter's link carries its own token (?token=...)\n"};
    if (path == "/experimenter") return {200, "text/html; charset=utf-8", experimenter_page()};
    // A session's error text (a file system's message) may not be UTF-8: replaced, never thrown.
    return {200, "application/json",
            study_status().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"};
  }

  HttpReply http(const std::string& resource) const {
    std::string path;
    auto query = parse_query(resource, path);
    if (path == "/experimenter" || path == "/experimenter.json") return experimenter(path, query["token"]);
    if (path != "/" && path != "/index.html") return {404, "text/plain", "not found\n"};
    if (query["token"] != token)
      return {403, "text/plain", "a participant link carries the access token (?token=...)\n"};
    return {200, "text/html; charset=utf-8", page(cfg)};
  }

  std::string refuse(const std::string& resource) {
    std::string path;
    auto query = parse_query(resource, path);
    if (path != "/ws") return "not found";
    if (query["token"] != token) return "wrong access token";
    const std::string id = query["participant"];
    if (id.empty()) return "a participant id is 1-40 letters, digits, '_' or '-'";
    if (!options.participants.empty() && !listed(id)) return "participant " + id + " is not one of this study's";
    const std::string key = key_of(id);
    if (!key.empty() && query["key"] != key)
      return "participant " + id + " is another browser's (their link carries their key)";
    if (current.count(id)) return "participant " + id + " is connected elsewhere";
    if (!participants.count(id) && static_cast<int>(participants.size()) >= options.max_participants)
      return "this server takes at most " + std::to_string(options.max_participants) + " participants";
    return "";
  }

  void open(ConnectionId connection, const std::string& resource) {
    std::string path;
    auto query = parse_query(resource, path);
    const std::string id = query["participant"];
    // Two handshakes of one id (or past the cap) may both have passed refuse(): one stays.
    const std::string why = refuse(resource);
    if (!why.empty()) {
      transport->close(connection, why);
      return;
    }
    auto it = participants.find(id);
    if (it == participants.end()) {
      Protocol protocol{options.out_dir, options.practice, options.minutes, options.overwrite};
      it = participants.emplace(id, std::make_unique<ParticipantSession>(cfg, protocol, id, teammates)).first;
      if (!options.quiet) {
        std::printf("guide: participant %s joined\n", id.c_str());
        std::fflush(stdout);
      }
    }
    const std::string key = key_for(id);
    connected[connection] = id;
    current[id] = connection;
    transport->send_text(connection, nlohmann::json{{"type", "key"}, {"key", key}}.dump());
    it->second->attach(std::make_shared<ConnectionOutbox>(*transport, connection));
  }

  void close(ConnectionId connection) {
    auto it = connected.find(connection);
    if (it == connected.end()) return;
    const std::string id = it->second;
    connected.erase(it);
    if (current.count(id) && current[id] == connection) {
      current.erase(id);
      participants.at(id)->detach();
    }
  }

  void message(ConnectionId connection, const std::string& text) {
    auto it = connected.find(connection);
    if (it != connected.end()) participants.at(it->second)->receive(text);
  }
};

GuideServer::GuideServer(const Config& cfg, const ServeOptions& options, DeciderFactory teammates)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.cfg = cfg;
  m.options = options;
  m.teammates = std::move(teammates);
  m.token = options.token.empty() ? random_token() : options.token;
  m.experimenter_token = options.experimenter_token.empty() ? random_token() : options.experimenter_token;
  // One token opens one door: a participant's link never reaches the experimenter's page.
  if (m.experimenter_token == m.token)
    throw std::invalid_argument("--serve: the experimenter's token is the participants'");
  const std::string problem = participant_list_problem(options.participants, options.max_participants);
  if (!problem.empty()) throw std::invalid_argument(problem);
  TransportHandlers handlers;
  handlers.http = [&m](const std::string& r) { return m.http(r); };
  handlers.refuse = [&m](const std::string& r) { return m.refuse(r); };
  handlers.open = [&m](ConnectionId c, const std::string& r) { m.open(c, r); };
  handlers.close = [&m](ConnectionId c) { m.close(c); };
  handlers.message = [&m](ConnectionId c, const std::string& t) { m.message(c, t); };
  m.transport = std::make_unique<Transport>(handlers);
}

GuideServer::~GuideServer() { finish(); }

// An address that cannot be bound (in use, not this machine's) is the user's to fix: bad input.
int GuideServer::listen() {
  try {
    return impl_->transport->listen(impl_->options.host, impl_->options.port);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}
const std::string& GuideServer::token() const { return impl_->token; }
const std::string& GuideServer::experimenter_token() const { return impl_->experimenter_token; }
std::string GuideServer::enrol(const std::string& id) { return impl_->key_for(id); }
void GuideServer::run() { impl_->transport->run(); }
void GuideServer::stop() { impl_->transport->stop(); }

std::map<std::string, SessionStats> GuideServer::finish() {
  std::map<std::string, SessionStats> stats;
  // Every session stops at once (none plays on while another writes its episode).
  for (auto& [id, session] : impl_->participants) session->request_stop();
  for (auto& [id, session] : impl_->participants) {
    session->stop();
    stats[id] = session->stats();
    if (!session->failure().empty()) stats[id].failure = session->failure();
  }
  return stats;
}

}  // namespace hns::serve

namespace hns {

using serve::GuideServer;

std::string participant_list_problem(const std::vector<std::string>& ids, int max_participants) {
  for (size_t i = 0; i < ids.size(); ++i) {
    if (!serve::valid_participant(ids[i]))
      return "--participants: '" + ids[i] + "' is not a participant id (1-40 letters, digits, '-' or '_')";
    if (std::find(ids.begin(), ids.begin() + i, ids[i]) != ids.begin() + i)
      return "--participants: '" + ids[i] + "' is named twice";
  }
  if (static_cast<int>(ids.size()) > max_participants)
    return "--participants: " + std::to_string(ids.size()) + " ids, more than --max-participants " +
           std::to_string(max_participants);
  return "";
}

std::pair<std::string, int> parse_serve_address(const std::string& text) {
  const size_t colon = text.rfind(':');
  const std::string host = colon == std::string::npos ? "127.0.0.1" : text.substr(0, colon);
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535 || host.empty())
    throw std::invalid_argument("--serve: '" + text + "' is not [HOST:]PORT (a port 0-65535)");
  return {host, static_cast<int>(p)};
}

namespace {
// The participants' link, the experimenter's, and each listed participant's own (with their key).
void print_links(GuideServer& server, const ServeOptions& options, int port) {
  const std::string base = "http://" + options.host + ":" + std::to_string(port);
  std::printf("guide: serving %s/?token=%s (a participant's link adds &participant=ID) -> %s\n", base.c_str(),
              server.token().c_str(), options.out_dir.c_str());
  std::printf("guide: experimenter: %s/experimenter?token=%s\n", base.c_str(), server.experimenter_token().c_str());
  for (const std::string& id : options.participants)
    std::printf("guide: participant %s: %s/?token=%s&participant=%s&key=%s\n", id.c_str(), base.c_str(),
                server.token().c_str(), id.c_str(), server.enrol(id).c_str());
  std::fflush(stdout);
}
}  // namespace

int serve_guidance(const Config& cfg, const ServeOptions& options, const DeciderFactory& teammates,
                   const std::function<void()>& bound) {
  const GuideStopSignals signals;
  GuideServer server(cfg, options, teammates);
  const int port = server.listen();
  if (bound) bound();
  print_links(server, options, port);
  // SIGINT/SIGTERM (request_guide_stop) end the server; its sessions keep what they played.
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done.load() && !guide_stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.stop();
  });
  // Joined however run() ends (an exception must not meet a joinable thread).
  struct Join {
    std::atomic<bool>& done;
    std::thread& thread;
    ~Join() {
      done.store(true);
      if (thread.joinable()) thread.join();
    }
  } join{done, watcher};
  server.run();
  done.store(true);
  const auto stats = server.finish();
  for (const auto& [id, s] : stats)
    std::printf("guide: participant %s: %d episodes, %.1f minutes%s%s\n", id.c_str(), s.episodes, s.minutes,
                s.failure.empty() ? "" : ", stopped by an error: ", s.failure.c_str());
  return static_cast<int>(stats.size());
}

}  // namespace hns
