#pragma once
// The server behind `hns guide --serve` and `hns bench serve`: the page over HTTP,
// one WebSocket and one ParticipantSession per participant.
#include <map>
#include <memory>
#include <string>

#include "hns/serve/serve.hpp"
#include "participant.hpp"

namespace hns::serve {

class GuideServer {
 public:
  GuideServer(const Config& cfg, const ServeOptions& options, DeciderFactory teammates);
  ~GuideServer();
  // Binds the address; returns the port (options.port 0: the one the system chose).
  int listen();
  const std::string& token() const;
  const std::string& experimenter_token() const;
  // A listed participant's key, made (OUT/ID.key) where they have none: their own link
  // carries it. Before run(), once the output folder exists.
  std::string enrol(const std::string& id);
  // Serves until stop() (from any thread).
  void run();
  void stop();
  // Stops every session (the episodes in progress kept, truncated); their figures.
  std::map<std::string, SessionStats> finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hns::serve
