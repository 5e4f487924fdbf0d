// The live view's server: foxglove.websocket.v1 over Boost.Beast, and the live page's files
// over plain HTTP on the same port (GET /, /page/...). One I/O thread serves every client.
//
// Thread model: publish(), publish_time(), add_channels() and status() may be called from any
// thread (the DDS loop); they encode the frame once per subscriber and push it into that
// client's ClientQueue under one mutex, then wake the I/O thread. They never wait for the
// network: a client that reads slowly or not at all only loses its own oldest data (counted, and
// told with a status message "drops"), so a viewer can never hold up a run.
//
// Client publishing (--allow-publish): a client's advertise is checked by `accept_client_topic`
// (the verb's policy: obstacle tracks only); without a policy every client advertise is refused
// with a status error. Accepted client messages are queued for take_client_messages(), which the
// verb's loop drains and validates.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tandem/view/client_queue.hpp"
#include "tandem/view/protocol.hpp"

namespace tandem::view {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  uint16_t port = 8765;                      // 0: any free port (port() tells which)
  std::size_t client_queue_bytes = 8u << 20;  // [bytes] per client, data frames
  std::string page_dir;                       // the live page's files ("" = no page)
  ServerInfo info;
  /// Client publishing: returns "" to accept a client channel, else why it is refused.
  /// Unset: every client advertise is refused.
  std::function<std::string(const ClientChannel&)> accept_client_topic;
};

struct ClientMessageIn {
  uint64_t client = 0;  // connection number
  ClientChannel channel;
  std::string payload;
};

struct ServerStats {
  uint64_t clients_total = 0;
  uint64_t frames_sent = 0;
  uint64_t data_dropped = 0;
};

class WsServer {
 public:
  /// Binds and listens (throws std::runtime_error naming the address on failure), starts the I/O thread.
  explicit WsServer(ServerOptions options);
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  uint16_t port() const { return port_; }
  /// Adds channels and advertises them to every connected client (and to every later one).
  void add_channels(const std::vector<Channel>& channels);
  /// One message of `channel_id` to every subscriber; `log_time_ns` goes into messageData.
  void publish(uint32_t channel_id, uint64_t log_time_ns, const uint8_t* data, std::size_t size);
  /// A time message to every client.
  void publish_time(uint64_t time_ns);
  /// A status message to every client.
  void status(StatusLevel level, const std::string& message, const std::string& id = {});
  /// Whether any client subscribes `channel_id` (to skip building what nobody reads).
  bool subscribed(uint32_t channel_id) const;
  std::size_t clients() const;
  /// Clients served so far, frames sent, data frames dropped (every client, also closed ones).
  ServerStats stats() const;
  /// Whether every open client has been sent everything queued for it.
  bool drained() const;
  std::vector<ClientMessageIn> take_client_messages();
  /// Sends a status to one client (e.g. why its message was refused).
  void status_to(uint64_t client, StatusLevel level, const std::string& message);

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
  uint16_t port_ = 0;
};

}  // namespace tandem::view
