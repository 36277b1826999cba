// The console's HTTP and WebSocket server on one address and port (websocketpp over
// standalone asio, one thread of its own). HTTP GETs go to `on_http`; WebSocket clients must
// ask for the Foxglove subprotocol. Messages to a client go through its bounded send queue
// (send_policy.hpp): a client that reads slower than the console writes loses data messages,
// never the console's memory or time.
//
// This header is C++17 (websocketpp 0.8 does not compile as C++20; its translation unit is
// built as C++17), and no websocketpp type appears in it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "beatsync/console/send_policy.hpp"

namespace beatsync::console {

struct WebServerOptions {
  std::string address = "127.0.0.1";  // the one address it listens on
  int port = 8765;                     // 0: any free port (port() says which)
  std::string subprotocol = "foxglove.websocket.v1";  // WebSocket clients must ask for it
  SendLimits limits;                   // each client's send queue
};

struct HttpReply {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
};

using ClientId = std::uint64_t;

struct WebServerHandlers {
  std::function<HttpReply(const std::string& resource)> on_http;  // "/path?query"
  std::function<void(ClientId)> on_open;
  std::function<void(ClientId, const std::string& text)> on_text;
  std::function<void(ClientId)> on_close;
};

struct WebServerStats {
  std::uint64_t clients_opened = 0;
  std::uint64_t clients_dropped = 0;     // disconnected by the send policy
  std::uint64_t messages_sent = 0;
  std::uint64_t data_dropped = 0;        // data messages dropped by the send policy
  std::uint64_t bytes_sent = 0;          // handed to the sockets
};

class WebServer {
 public:
  // Listens at once. Throws InputError naming address:port if it cannot (bad address, in use).
  WebServer(const WebServerOptions& options, WebServerHandlers handlers);
  ~WebServer();  // closes every client and stops its thread
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const;
  // Thread-safe. `is_data`: a channel's message, which the send policy may drop.
  void Send(ClientId client, std::string message, bool binary, bool is_data);
  void Close(ClientId client, const std::string& reason);
  WebServerStats stats() const;
  std::size_t clients() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beatsync::console
