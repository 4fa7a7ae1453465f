// Numbers in messages, as printf's %g prints them (std::to_string gives 6 fixed decimals: "-0.000000"
// for -1e-7).
#pragma once

#include <cstdio>
#include <string>

namespace numfmt {
inline std::string g(double v)
{
	char b[32];
	std::snprintf(b, sizeof b, "%g", v);
	return b;
}
} // namespace numfmt
