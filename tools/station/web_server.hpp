// The station's local web server: static files for the page, a few JSON
// GETs, and the page's WebSocket, on Boost.Beast over the station's single
// io_context thread. Listens on 127.0.0.1 only: the page drives a machine.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

namespace tools::station {

struct HttpReply {
  std::string content_type = "application/json";
  std::string body;
};

class WebClient;  // one page's WebSocket

struct WebHandlers {
  // A GET under /api/ (the path after it, query excluded); nullopt: 404.
  std::function<std::optional<HttpReply>(const std::string& path)> api;
  std::function<void(WebClient&)> on_open;
  std::function<void(WebClient&, const std::string& text)> on_message;
  std::function<void(WebClient&)> on_close;
};

class WebClient {
 public:
  virtual ~WebClient() = default;
  // Queues a text message; a client that does not read loses the oldest
  // droppable messages first, so memory stays bounded.
  virtual void Send(std::string text, bool droppable) = 0;
  virtual std::uint64_t id() const = 0;
};

class WebServer {
 public:
  // Throws std::runtime_error when the port cannot be bound (saying what to do).
  WebServer(boost::asio::io_context& io, std::uint16_t port, std::string web_root, WebHandlers handlers);
  ~WebServer();
  std::uint16_t port() const;
  // Every open WebSocket.
  void Broadcast(const std::string& text, bool droppable);
  std::size_t client_count() const;

  struct State;  // shared with the sessions

 private:
  std::shared_ptr<State> state_;
};

// The file under web_root a GET target names, or nullopt for anything that
// is not a plain path of the page's folders (traversal, odd characters).
std::optional<std::string> StaticPath(const std::string& web_root, const std::string& target);
std::string ContentType(const std::string& path);

}  // namespace tools::station
