// Child processes of the tandem executable: the launcher's one `tandem run` per process of a
// deployment, and the campaign's runs. One way to start them, so that both get the same
// guarantees (no child outlives its parent).
#pragma once
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace tandem::app {

/// Starts argv (argv[0] is the executable's path, run as given, no PATH search) as a child
/// process that cannot outlive this one: it gets SIGTERM when its parent dies (also when the
/// parent is killed with -9), and exits at once if the parent died before that was set up.
/// With `log`, the child's stdout and stderr go to that file (created or truncated; left as
/// they are if it cannot be opened). Returns the child's pid, or -1 when fork fails. When the
/// exec fails the child writes "<who>: execv: <reason>" to its stderr and exits with 127.
pid_t spawn_child(const std::vector<std::string>& argv, const std::optional<std::string>& log, const std::string& who);

}  // namespace tandem::app
