// Where tandem's shipped data lives: the scenarios, deployments, QoS profiles, IDL and the
// report program. An installed tandem (bin/tandem) finds them in its own prefix,
// <prefix>/share/tandem/{scenarios,deploy,qos,idl,report}; a tandem run from a build tree finds
// them in the source tree it was built from (scenarios/, ..., components/report). Never in the
// current directory: a relative path the user gives stays relative to the current directory,
// and only the defaults come from here.
#pragma once
#include <filesystem>
#include <string>

namespace tandem::app {

/// The path of the running executable (/proc/self/exe; "tandem" if it cannot be read): the
/// program the launcher and the campaign start as child processes, and where data_dir() looks.
std::string self_exe_path();

struct DataDir {
  std::filesystem::path root;    // holds scenarios/, deploy/, qos/, idl/
  std::filesystem::path report;  // the report program (src/main.mjs, node_modules/)
};

/// The data directory of an executable at `exe`: <exe's dir>/../share/tandem when it holds
/// idl/topics.json (installed), else `source_dir` when it does (a build tree). Throws
/// std::runtime_error naming both places when neither does.
DataDir locate_data_dir(const std::filesystem::path& exe, const std::filesystem::path& source_dir);

/// locate_data_dir for the running executable (/proc/self/exe) and the source tree this
/// binary was built from.
const DataDir& data_dir();

/// A default data file, `relative` (e.g. "deploy/single-process.json") under data_dir().root.
std::string default_data_file(const std::string& relative);

}  // namespace tandem::app
