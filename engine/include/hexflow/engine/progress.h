/// A process-wide progress hook: long loops (CG iterations, refinement rounds) call
/// progress_tick() so that a front end can show that work goes on. Costs one relaxed atomic
/// load when no handler is installed. The handler must be thread-safe and cheap.
#pragma once
#include <functional>

namespace hexflow {

/// Installs (or, with an empty function, removes) the handler. Not thread-safe against ticks:
/// install before starting work, remove after.
void set_progress_handler(std::function<void()> handler);

/// Calls the handler, if any.
void progress_tick();

}  // namespace hexflow
