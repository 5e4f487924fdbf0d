// Reading a parameter file's plain sections (helicopter params and adaptation gains): a section
// whose keys are all numbers with fixed bounds, as a table of (key, field, bounds).
#pragma once
#include <initializer_list>

#include "tandem/common/json_reader.hpp"

namespace tandem::helicopter::detail {

/// A number of a section: `key` in [lo, hi], stored in `*value`.
struct NumberField {
  const char* key;
  double* value;
  double lo, hi;
};

/// Reads the section `name` of `root`: the fields in the order given (an error names the first
/// bad one), and no other key.
inline void read_numbers(config::JsonReader& root, const char* name, std::initializer_list<NumberField> fields) {
  config::JsonReader s = root.child(name);
  for (const NumberField& f : fields) *f.value = s.number_in(f.key, f.lo, f.hi);
  s.done();
}

}  // namespace tandem::helicopter::detail
