#pragma once
// Numbers read from JSON documents (frames.jsonl, dataset.json, generator configs, poses; docs/
// reliability.md): every quantity of handforge fits a float32 (depths, joint positions, angles,
// noise parameters), so a number outside the float range (1e308) is refused where it is read
// instead of becoming inf in a float and null when written back (the parser itself refuses a
// literal beyond double range, 1e400). Integers (seeds, counts, indices) are exact 64-bit values and are not limited.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace handforge {

// Finite and |v| <= the largest float: a value every float32 quantity of handforge can hold.
inline bool within_float_range(double v) { return std::abs(v) <= std::numeric_limits<float>::max(); }

// Throws Error("WHERE: FIELD: 1e+308, expected a number within the float range (|x| <= 3.40282e+38)")
// for the first floating-point number of `j` (at any depth) beyond float range; FIELD is its path
// ("sampling.shape.hand_length_m[1]").
void require_float_range(const nlohmann::json& j, const std::string& where);

}  // namespace handforge
