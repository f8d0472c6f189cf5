// The panic handler is declared once, in core (core may not include hal):
// auvplan/core/assert.h says who defines auvplan::panic(file, line,
// message) - libauvplan_port_linux on Linux, the program itself otherwise.
#pragma once

#include <auvplan/core/assert.h>
