// Internal to tandem_transport: a file's whole content, for the loaders that parse text they
// also accept from memory (the QoS profiles, the topic table).
#pragma once
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace tandem::transport::detail {

/// The bytes of the file at `path`, or nullopt if it cannot be opened.
inline std::optional<std::string> read_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace tandem::transport::detail
