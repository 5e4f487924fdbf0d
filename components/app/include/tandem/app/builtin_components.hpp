// The composition root's list of component kinds: every built-in shell, registered once.
#pragma once

namespace tandem::app {

/// Registers every built-in shell (safe to call repeatedly).
void register_builtin_components();

}  // namespace tandem::app
