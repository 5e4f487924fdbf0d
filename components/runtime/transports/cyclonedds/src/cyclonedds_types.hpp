// The Cyclone type registry: for every IDL struct, by wire type name ("tandem::msg::X"), the
// idlc topic descriptor and the converters between the project struct and idlc's C struct.
// Implemented by the generated cyclonedds_types_gen.cpp (idl/codegen/gen_cyclone.py).
//
// Internal to the Cyclone backend (and its tests): includes Cyclone headers.
#pragma once
#include <cstddef>
#include <cstring>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "dds/dds.h"

namespace tandem::transport::cyclonedds {

struct CycloneType {
  const char* type_name;                       // wire name, identical to the descriptor's m_typename
  const dds_topic_descriptor_t* descriptor;    // idlc's tandem_msg_X_desc
  std::size_t c_size;                          // sizeof(tandem_msg_X)
  std::size_t c_align;                         // alignof(tandem_msg_X)
  void* (*new_project)();                      // new tandem::msg::X{}
  void (*delete_project)(void*);
  /// Project struct -> zeroed C struct. Allocates sequence buffers and unbounded strings.
  /// Throws TransportError naming the field when a value exceeds its IDL bound; the C struct
  /// is then still safe to pass to free_c.
  void (*to_c)(const void* project, void* c);
  /// C struct -> project struct (overwrites every field). Never frees the C struct.
  void (*from_c)(const void* c, void* project);
  /// Frees what to_c allocated (not the struct itself) and zeroes the pointers.
  void (*free_c)(void* c);
};

/// Every struct of the IDL, in IDL order.
std::span<const CycloneType> cyclone_types();

/// The entry for a wire type name, or nullptr.
inline const CycloneType* find_cyclone_type(std::string_view type_name) {
  for (const CycloneType& t : cyclone_types())
    if (type_name == t.type_name) return &t;
  return nullptr;
}

/// A C sample buffer sized and aligned for one type, holding to_c's allocations until it is
/// cleared or destroyed.
class CSample {
 public:
  explicit CSample(const CycloneType& type) : type_(&type), bytes_(type.c_size + type.c_align) {
    std::size_t space = bytes_.size();
    void* p = bytes_.data();
    ptr_ = std::align(type.c_align, type.c_size, p, space);
    std::memset(ptr_, 0, type.c_size);
  }
  ~CSample() { clear(); }
  CSample(const CSample&) = delete;
  CSample& operator=(const CSample&) = delete;

  /// Converts `project` into this buffer (after releasing a previous conversion). On a bound
  /// violation the partial allocations are released before the TransportError propagates.
  void assign(const void* project) {
    clear();
    try {
      type_->to_c(project, ptr_);
      filled_ = true;
    } catch (...) {
      type_->free_c(ptr_);
      std::memset(ptr_, 0, type_->c_size);
      throw;
    }
  }
  void clear() {
    if (filled_) {
      type_->free_c(ptr_);
      std::memset(ptr_, 0, type_->c_size);
      filled_ = false;
    }
  }
  void* get() { return ptr_; }
  const void* get() const { return ptr_; }

 private:
  const CycloneType* type_;
  std::vector<unsigned char> bytes_;
  void* ptr_ = nullptr;
  bool filled_ = false;
};

}  // namespace tandem::transport::cyclonedds
