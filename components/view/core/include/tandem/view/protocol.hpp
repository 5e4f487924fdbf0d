// The messages of the Foxglove WebSocket protocol, foxglove.websocket.v1 (the subprotocol
// Foxglove, Lichtblick and ROS 2's foxglove_bridge speak), as far as tandem's server uses them.
//
// Server to client: text frames serverInfo, status, advertise, unadvertise (JSON); binary frames
// messageData (op 0x01: subscription id u32 LE, receive timestamp u64 LE [ns], payload) and
// time (op 0x02: timestamp u64 LE [ns]). Client to server: text frames subscribe, unsubscribe,
// advertise, unadvertise; binary frame clientMessageData (op 0x01: client channel id u32 LE,
// payload). Encoding and parsing only: no sockets, no clock.
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::view {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

/// A client frame that is not a valid protocol message; the text names the field at fault.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One server channel: a topic with its message encoding and schema.
struct Channel {
  uint32_t id = 0;
  std::string topic;
  std::string encoding;         // "cdr" (tandem topics) or "json" (the scene)
  std::string schema_name;      // "tandem::msg::VehicleState", "foxglove.SceneUpdate"
  std::string schema;           // the schema text (omgidl or JSON Schema)
  std::string schema_encoding;  // "omgidl" or "jsonschema"
};

enum class StatusLevel : int { Info = 0, Warning = 1, Error = 2 };

struct ServerInfo {
  std::string name;
  std::vector<std::string> capabilities;          // "time", "clientPublish"
  std::vector<std::string> supported_encodings;   // client publish encodings ("json")
  std::map<std::string, std::string> metadata;
  std::string session_id;
};

std::string server_info_json(const ServerInfo& info);
std::string advertise_json(const std::vector<Channel>& channels);
std::string unadvertise_json(const std::vector<uint32_t>& channel_ids);
std::string status_json(StatusLevel level, const std::string& message, const std::string& id = {});
/// Binary messageData: 0x01, subscription id, receive timestamp [ns], payload bytes.
std::string message_data(uint32_t subscription_id, uint64_t receive_time_ns, const uint8_t* payload, std::size_t size);
/// Binary time: 0x02, timestamp [ns].
std::string time_message(uint64_t time_ns);

/// A client's text message.
struct ClientChannel {
  uint32_t id = 0;
  std::string topic, encoding, schema_name;
};
struct ClientOp {
  enum class Kind { Subscribe, Unsubscribe, Advertise, Unadvertise, Other };
  Kind kind = Kind::Other;
  std::string op;                                          // the "op" text as sent
  std::vector<std::pair<uint32_t, uint32_t>> subscribe;    // (subscription id, channel id)
  std::vector<uint32_t> ids;                               // unsubscribe: subscription ids; unadvertise: channel ids
  std::vector<ClientChannel> advertise;
};
/// Parses a client text frame; throws ProtocolError naming the JSON path at fault ("subscriptions[0].channelId").
/// Ops the server does not implement come back as Kind::Other with their `op`.
ClientOp parse_client_text(const std::string& text);

/// A client's binary clientMessageData frame.
struct ClientMessage {
  uint32_t channel_id = 0;
  std::string payload;
};
/// Throws ProtocolError for a frame shorter than 5 bytes or with another op than 0x01.
ClientMessage parse_client_binary(const uint8_t* data, std::size_t size);

/// Little-endian reads of the binary server frames (for tests and tools).
uint32_t read_u32_le(const uint8_t* p);
uint64_t read_u64_le(const uint8_t* p);

}  // namespace tandem::view
