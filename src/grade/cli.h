// The `grade` and `gen` subcommands of pipetrace (issue 5): their options live here, so the
// command's main only adds them and runs them.
#pragma once
#include <memory>
#include <optional>

namespace CLI {
class App;
}

namespace pt::grade {

struct Commands;
struct CommandsDeleter {
  void operator()(Commands* c) const;
};
using CommandsPtr = std::unique_ptr<Commands, CommandsDeleter>;

// Adds `grade` and `gen` to the app (before it parses).
CommandsPtr add_commands(CLI::App& app);
// After parsing: the exit code of the one that was chosen, or nothing if neither was.
std::optional<int> run_commands(const Commands& c);

}  // namespace pt::grade
