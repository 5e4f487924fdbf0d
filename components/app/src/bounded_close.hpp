// The teardown of a finished run, bounded: a vendor that deadlocks while it closes its
// entities must not keep the process of a finished run alive.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace tandem::app {

/// Runs `close` (deleting a finished run's DDS entities and participant). If it has not
/// returned after `bound`, hands a warning naming `what` to `say` and ends the process with
/// `exit_code` (std::_Exit: no destructor runs, so nothing of the hung teardown is waited for).
/// Call it only once everything the run produces is written. The case it is for: Fast DDS
/// 2.9.1's lock-order inversions between a writer's matched_reader_remove and its flow
/// controller's thread (eProsima/Fast-DDS#3468, #5432, fixed after 2.9.1).
void close_bounded(const std::string& what, std::chrono::milliseconds bound, int exit_code,
                   const std::function<void(const std::string&)>& say, const std::function<void()>& close);

}  // namespace tandem::app
