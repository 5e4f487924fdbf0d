// corrupt_payloads IN OUT EVERY [replace|insert]: copies the MCAP recording IN to OUT (schemas,
// channels, metadata, every message) with a payload that no decoder may accept in place of every
// EVERY-th message of each channel (replace, the default), or as an extra message right after it,
// same log time (insert: the valid recording is still all there). The damage, in turn: cut by 4 bytes (more than the padding), the encapsulation made
// big-endian CDR (00 00), 8 bytes appended (more than the padding). The chunks of OUT are valid
// (their CRCs are over the corrupted bytes): what a recorder that stored damaged payloads, or a
// tool that edited the file, leaves. Prints one line per channel: "<topic> <valid> <corrupted>".
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <vector>

#include "tandem/recorder/mcap.hpp"

using namespace tandem::recorder;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::cerr << "usage: corrupt_payloads IN OUT EVERY [replace|insert]\n";
    return 2;
  }
  const bool insert = argc == 5 && std::string(argv[4]) == "insert";
  const std::string out = argv[2];
  const long every = std::atol(argv[3]);
  if (every < 1) return 2;
  try {
    const McapReader r = McapReader::open(argv[1]);
    std::filesystem::remove(out + ".active");
    McapWriter w(out);
    std::map<uint16_t, uint16_t> schema_ids, channel_ids;
    for (const auto& [id, s] : r.schemas()) schema_ids[id] = w.add_schema(s.name, s.encoding, s.data);
    for (const auto& [id, c] : r.channels())
      channel_ids[id] = w.add_channel(schema_ids.at(c.schema_id), c.topic, c.message_encoding, c.metadata);
    for (const auto& m : r.metadata()) w.write_metadata(m.name, m.values);
    std::map<uint16_t, long> seen, valid, corrupted;
    r.for_each_message([&](const MessageView& m) {
      std::vector<uint8_t> p(m.data, m.data + m.size);
      const uint16_t channel = channel_ids.at(m.channel_id);
      const long n = seen[m.channel_id]++;
      if (n % every != every - 1 || insert) ++valid[m.channel_id];
      if (n % every == every - 1) {
        if (insert) w.write_message(channel, m.sequence, m.log_time, m.publish_time, p.data(), p.size(), 0);
        const long kind = corrupted[m.channel_id]++ % 3;
        if (kind == 0 && p.size() >= 8) p.resize(p.size() - 4);
        else if (kind == 1 && p.size() >= 2) p[1] = 0x00;
        else p.insert(p.end(), 8, 0xA5);
      }
      w.write_message(channel, m.sequence, m.log_time, m.publish_time, p.data(), p.size(), 0);
    });
    w.close();
    for (const auto& [id, c] : r.channels()) std::cout << c.topic << " " << valid[id] << " " << corrupted[id] << "\n";
  } catch (const std::exception& e) {
    std::cerr << "corrupt_payloads: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
