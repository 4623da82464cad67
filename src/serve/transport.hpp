#pragma once
// The page's network endpoint: HTTP for the page, a WebSocket per participant
// (websocketpp on standalone asio). websocketpp does not build as C++20, so this
// header is C++17 and names nothing of the rest of hns; transport.cpp alone
// includes websocketpp.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace hns::serve {

using ConnectionId = uint64_t;

struct HttpReply {
  int status = 200;
  std::string content_type = "text/html; charset=utf-8";
  std::string body;
};

struct TransportHandlers {
  // GET of a path (with its query): the reply.
  std::function<HttpReply(const std::string& resource)> http;
  // A WebSocket upgrade of `resource`: empty to accept, else the reason it is refused.
  std::function<std::string(const std::string& resource)> refuse;
  std::function<void(ConnectionId, const std::string& resource)> open;
  std::function<void(ConnectionId)> close;
  std::function<void(ConnectionId, const std::string& text)> message;
};

// Every handler runs on the thread that called run(); send_* and stop() may be
// called from any thread.
class Transport {
 public:
  explicit Transport(TransportHandlers handlers);
  ~Transport();
  // Binds host:port (port 0: any free one); returns the port bound. Throws
  // std::runtime_error naming the address when it cannot.
  int listen(const std::string& host, int port);
  void run();
  void stop();
  // Queues a message; false (and nothing queued) when the connection is gone or
  // already holds more than `max_buffered` bytes unsent.
  bool send_text(ConnectionId id, const std::string& text);
  bool send_binary(ConnectionId id, const std::string& bytes, size_t max_buffered = 1 << 20);
  // Closes one connection (normal closure, with a reason).
  void close(ConnectionId id, const std::string& reason);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A WebSocket client (hns bench serve and the tests): text and binary messages
// arrive on its own thread.
class Client {
 public:
  struct Handlers {
    std::function<void(const std::string& text)> text;
    std::function<void(const std::string& bytes)> binary;
    std::function<void()> closed;
  };
  // Connects to ws://host:port/resource; throws std::runtime_error if it cannot.
  Client(const std::string& host, int port, const std::string& resource, Handlers handlers);
  ~Client();
  void send(const std::string& text);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hns::serve
