// Running the lightguide command from the CLI tests.
#pragma once

#include <filesystem>
#include <string>

namespace lg::test {

struct command_result {
  int code;         // exit status, -1 if the process did not exit normally
  std::string out;  // stdout and stderr
};

// Runs `lightguide ARGS` through the shell.
command_result run_lightguide(const std::string& args);

// An empty directory under the temporary directory, named after the test.
std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name);

}  // namespace lg::test
