// A blocking WebSocket client for the tests (websocketpp over standalone asio, one thread of
// its own): the Foxglove-protocol client of the console tests, and the DevTools connection to
// headless Chromium. Stall() stops it reading, as a browser tab that froze would, so that a
// test can see what the server does with a client that takes nothing.
//
// C++17, like the console's server: websocketpp 0.8 does not compile as C++20.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace beatsync::testing {

class WsClient {
 public:
  struct Message {
    bool binary = false;
    std::string data;
  };
  // Connects to `url` (ws://host:port/path) asking for `subprotocol` (empty: none). Throws
  // std::runtime_error saying why when it cannot within `timeout` (refused, handshake failed).
  // `receive_buffer_bytes` > 0 sets the socket's SO_RCVBUF (a small one makes a stalled client
  // back up at once, rather than after the kernel's megabytes).
  WsClient(const std::string& url, const std::string& subprotocol, std::chrono::milliseconds timeout,
           int receive_buffer_bytes = 0);
  ~WsClient();
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  void SendText(const std::string& text);
  // The next message, waiting up to `timeout` (nullopt: none came, or the connection closed).
  std::optional<Message> Receive(std::chrono::milliseconds timeout);
  bool open() const;
  std::string subprotocol() const;  // the one the server selected
  // Stops reading from the socket (its thread blocks) until Resume: the server's data piles up
  // in its own queue and the kernel's buffers.
  void Stall();
  void Resume();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beatsync::testing
