// The engines' messages print numbers as %g (../core/num_format.hpp).
#pragma once

#include "../core/num_format.hpp"

namespace yade {
namespace ext {
	using numfmt::g;
} // namespace ext
} // namespace yade
