// Programmer-error checks for the portable layers. The check stays in every
// build type; a failed check calls auvplan::panic, which core declares but
// does not define (link-time substitution).
#pragma once

namespace auvplan {

/// Called by a failed AUVPLAN_ASSERT; must never return. Defined by
/// libauvplan_port_linux (auvplan::port_linux: prints "auvplan panic:
/// file:line: message" to stderr, then abort()), so a Linux program that
/// links it has one. A program that links only auvplan::core (or core and
/// auvplan::node: firmware, another OS, a test binary) must define it
/// itself, exactly once; otherwise the link fails with an undefined
/// reference. Should be safe to call from any context, an interrupt
/// included. Example: tests/install/consumer/main.cpp, docs/library.md.
[[noreturn]] void panic(const char* file, int line, const char* message) noexcept;

}  // namespace auvplan

#define AUVPLAN_ASSERT(cond)                                  \
  do {                                                        \
    if (!(cond)) ::auvplan::panic(__FILE__, __LINE__, #cond); \
  } while (false)
