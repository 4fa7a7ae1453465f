// Deterministic random numbers shared by the C++ tests and the fuzzer.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace testutil {

// splitmix64: the same sequence on every platform and standard library, so that the constructed
// cases and the fuzz sets do not depend on the standard library's distributions
struct Rng {
	std::uint64_t s;
	explicit Rng(std::uint64_t seed) : s(seed) { }
	std::uint64_t next()
	{
		std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
		z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
		z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
		return z ^ (z >> 31);
	}
	double      unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
	double      uniform(double a, double b) { return a + (b - a) * unit(); }
	std::size_t below(std::size_t n) { return n ? std::size_t(next() % n) : 0; }
	bool        chance(double p) { return unit() < p; }
	double      logUniform(double lo10, double hi10) { return std::pow(10.0, uniform(lo10, hi10)); }
	template <class T> T pick(std::initializer_list<T> v) { return v.begin()[below(v.size())]; }
	template <class T> const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }
};

} // namespace testutil
