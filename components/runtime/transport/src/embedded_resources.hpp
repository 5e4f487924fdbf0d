// Internal: files embedded into the library at build time (tools/embed_resources.py writes
// the definitions into the build tree), so binaries work from any directory.
#pragma once
#include <cstddef>

namespace tandem::transport::embedded {
extern const char kQosProfilesXml[];  // qos/profiles.xml
extern const std::size_t kQosProfilesXmlSize;
extern const char kTopicsJson[];  // idl/topics.json
extern const std::size_t kTopicsJsonSize;
}  // namespace tandem::transport::embedded
