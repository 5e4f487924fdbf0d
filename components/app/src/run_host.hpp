// `tandem run` and `tandem launch`: host components in this process, or start and supervise
// the processes of a deployment. Both execute a plan (run_plan.hpp) decided before anything
// runs.
#pragma once
#include <string>

#include "run_options.hpp"

namespace tandem::app {

/// Hosts the chosen process's components; returns the exit code (0 done, 2 aborted or a
/// component's end-of-run check failed, 1 error).
int run_here(const RunArgs& args);

/// Starts one `tandem run` per process of the deployment (with `host`: per process of that
/// host) and supervises them: when one fails, the others get the Progress lease plus 1.5 s to
/// abort by themselves (naming the culprit), then the rest are terminated. Returns 0 only if
/// every process exited 0.
///
/// Run id: `run_id` if given; otherwise, with `host`, derived from the configuration (the
/// scenario's config hash and the domain, like `tandem run`), so the launchers of every host
/// agree without talking to each other; without `host`, fresh from the wall clock.
int launch(const RunArgs& args, const std::string& self_exe);

/// An on/off switch of the environment, on when unset; anything else is an error naming it
/// (TANDEM_WRITE_BATCH, TANDEM_SHARED_MEMORY, TANDEM_ICEORYX).
bool env_switch_on(const char* name);

/// "exited with code 3", "was killed by signal Killed": a child's waitpid status in words.
std::string describe_exit(int status);

/// A process placed on a host must run on that host: its participants are pinned to the host's
/// interface address, which must therefore be one of this machine's.
struct Deployment;
void check_host_is_here(const Deployment& d, const std::string& host);

}  // namespace tandem::app
