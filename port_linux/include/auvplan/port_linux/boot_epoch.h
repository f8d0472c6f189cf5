// The run number of a node process, for the Heartbeat Epoch
// (node::NodeConfig::epoch, docs/node.md "Restarts").
#pragma once

#include <cstdint>

#include "auvplan/port_linux/status.h"

namespace auvplan::port_linux {

/// With counter_path: a persisted boot counter. Reads the decimal counter
/// in the file (a missing file counts as 0), adds 1 (wraps at 2^32), writes
/// it back through a temporary file (write, fsync, rename: a crash leaves
/// the old or the new value, never a torn one) and sets `epoch` to the new
/// value mod 16, so consecutive runs always differ. Fails, naming the file
/// and the reason, on a file that is not one decimal number below 2^32 or
/// on an I/O error; `epoch` is then unchanged.
/// With counter_path == nullptr: 4 random bits from getrandom(2) (no state;
/// a restart repeats the previous Epoch with probability 1/16).
/// Worst case: one open, one read of at most 64 bytes, one write, one fsync
/// and one rename (or one getrandom call). No heap.
[[nodiscard]] Status boot_epoch(const char* counter_path, std::uint8_t& epoch);

}  // namespace auvplan::port_linux
