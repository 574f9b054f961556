#include <stdexcept>

#include "app/commands.h"

namespace app {

// Placeholder while the hand module is being written; replaced before it is committed.
void AddHandCommand(CLI::App& app, Runner* runner) {
  auto* sub = app.add_subcommand("hand", "(being written)");
  sub->callback([runner] { *runner = [] () -> int { throw std::runtime_error("not yet"); }; });
}

}  // namespace app
