#include "tandem/view/protocol.hpp"

#include <nlohmann/json.hpp>

namespace tandem::view {

namespace {
using nlohmann::json;

void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

uint32_t get_id(const json& j, const char* field, const std::string& path) {
  if (!j.is_object() || !j.contains(field)) throw ProtocolError(path + "." + field + ": missing");
  const json& v = j.at(field);
  if (!v.is_number_unsigned() || v.get<uint64_t>() > UINT32_MAX)
    throw ProtocolError(path + "." + field + ": not an unsigned 32-bit integer");
  return v.get<uint32_t>();
}
std::string get_text(const json& j, const char* field, const std::string& path) {
  if (!j.contains(field) || !j.at(field).is_string()) throw ProtocolError(path + "." + field + ": missing or not a string");
  return j.at(field).get<std::string>();
}
const json& get_array(const json& j, const char* field) {
  if (!j.contains(field) || !j.at(field).is_array()) throw ProtocolError(std::string(field) + ": missing or not an array");
  return j.at(field);
}
}  // namespace

std::string server_info_json(const ServerInfo& info) {
  json j{{"op", "serverInfo"},
         {"name", info.name},
         {"capabilities", info.capabilities},
         {"supportedEncodings", info.supported_encodings},
         {"metadata", info.metadata},
         {"sessionId", info.session_id}};
  return j.dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_json(const std::vector<uint32_t>& ids) {
  return json{{"op", "unadvertise"}, {"channelIds", ids}}.dump();
}

std::string status_json(StatusLevel level, const std::string& message, const std::string& id) {
  json j{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  return j.dump();
}

std::string message_data(uint32_t subscription_id, uint64_t receive_time_ns, const uint8_t* payload, std::size_t size) {
  std::string s;
  s.reserve(13 + size);
  s.push_back(static_cast<char>(0x01));
  put_u32(s, subscription_id);
  put_u64(s, receive_time_ns);
  s.append(reinterpret_cast<const char*>(payload), size);
  return s;
}

std::string time_message(uint64_t time_ns) {
  std::string s;
  s.push_back(static_cast<char>(0x02));
  put_u64(s, time_ns);
  return s;
}

ClientOp parse_client_text(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ProtocolError(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw ProtocolError("not a JSON object");
  ClientOp op;
  op.op = get_text(j, "op", "");
  if (op.op == "subscribe") {
    op.kind = ClientOp::Kind::Subscribe;
    const json& a = get_array(j, "subscriptions");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string path = "subscriptions[" + std::to_string(i) + "]";
      op.subscribe.emplace_back(get_id(a[i], "id", path), get_id(a[i], "channelId", path));
    }
  } else if (op.op == "unsubscribe" || op.op == "unadvertise") {
    op.kind = op.op == "unsubscribe" ? ClientOp::Kind::Unsubscribe : ClientOp::Kind::Unadvertise;
    const char* field = op.op == "unsubscribe" ? "subscriptionIds" : "channelIds";
    const json& a = get_array(j, field);
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number_unsigned() || a[i].get<uint64_t>() > UINT32_MAX)
        throw ProtocolError(std::string(field) + "[" + std::to_string(i) + "]: not an unsigned 32-bit integer");
      op.ids.push_back(a[i].get<uint32_t>());
    }
  } else if (op.op == "advertise") {
    op.kind = ClientOp::Kind::Advertise;
    const json& a = get_array(j, "channels");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string path = "channels[" + std::to_string(i) + "]";
      ClientChannel c;
      c.id = get_id(a[i], "id", path);
      c.topic = get_text(a[i], "topic", path);
      c.encoding = get_text(a[i], "encoding", path);
      c.schema_name = a[i].contains("schemaName") && a[i]["schemaName"].is_string() ? a[i]["schemaName"].get<std::string>() : "";
      op.advertise.push_back(std::move(c));
    }
  }
  return op;
}

uint32_t read_u32_le(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
uint64_t read_u64_le(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

ClientMessage parse_client_binary(const uint8_t* data, std::size_t size) {
  if (size < 5) throw ProtocolError("binary client frame of " + std::to_string(size) + " bytes: shorter than op + channel id");
  if (data[0] != 0x01) throw ProtocolError("binary client frame op " + std::to_string(data[0]) + ": only 1 (clientMessageData) exists");
  ClientMessage m;
  m.channel_id = read_u32_le(data + 1);
  m.payload.assign(reinterpret_cast<const char*>(data + 5), size - 5);
  return m;
}

}  // namespace tandem::view
