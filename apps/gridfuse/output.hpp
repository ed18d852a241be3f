#pragma once

// Output folders of `run` and `evaluate`: staged, swapped in whole, and cleaned up on interrupt.

#include <filesystem>
#include <memory>
#include <string>

#include "gridfuse/io/output_dir.hpp"

namespace gridfuse::cli {

/// Blocks SIGINT, SIGTERM and SIGHUP in every thread and starts one thread that waits for them:
/// on a signal it removes the staging folders opened so far and exits with 128 + the signal.
/// Call first in `main`, before any other thread starts.
void handleInterrupts();

/// An OutputDir whose staging folder the interrupt handler removes.
[[nodiscard]] std::unique_ptr<OutputDir> openOutput(const std::filesystem::path& target,
                                                    const std::string& kind, bool force);

}  // namespace gridfuse::cli
