// How a subcommand's failures become exit statuses and one readable line on stderr.
#pragma once

#include <exception>
#include <functional>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace atlas {

/// Runs `body`; returns 0, or prints "atlas-bench <command>: <what>" and returns 2 for a bad
/// argument (std::invalid_argument) and 1 for any other failure.
inline int exit_status_of(const char* command, const std::function<void()>& body) {
  try {
    body();
  } catch (const std::invalid_argument& e) {
    std::cerr << "atlas-bench " << command << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "atlas-bench " << command << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

/// main's runner of one command: -1 when `cmd` is not the command given, else exit_status_of(name,
/// body): the one error path of a command whose body throws.
inline std::function<int()> when_parsed(CLI::App* cmd, const char* name, std::function<void()> body) {
  return [cmd, name, body = std::move(body)] { return cmd->parsed() ? exit_status_of(name, body) : -1; };
}

}  // namespace atlas
