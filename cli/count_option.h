// A count option (photons, seed, threads, ...) read as the spec reads numbers (1e6, 2.5e5,
// 1000000; lg::parse_count), so that the command line and the spec accept the same text; a bad
// value is an error naming the option.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli/run_command.h"

namespace lg {

template <typename T>
CLI::Option* add_count(CLI::App* app, const std::string& name, std::optional<T>& target, uint64_t lo,
                       uint64_t hi, const std::string& description) {
  const std::string flag = name.substr(name.rfind(',') == std::string::npos ? 0 : name.rfind(',') + 1);
  return app
      ->add_option_function<std::string>(
          name,
          [&target, flag, lo, hi](const std::string& text) {
            try {
              target = T(parse_count(text, lo, hi));
            } catch (const std::invalid_argument& e) {
              throw CLI::ValidationError(flag, e.what());
            }
          },
          description)
      ->type_name("N");
}

}  // namespace lg
