#pragma once
// Numbers in the text label files of the public layouts (ICVL labels.txt, MSRA joint.txt, the NYU
// 14-joint file): whitespace-separated decimals. Values are float32 quantities (the datasets'
// precision); they are written as the shortest decimal that reads back as the same float, so a
// file read and written again is unchanged.
#include <string>
#include <string_view>
#include <vector>

namespace handforge::generator {

// Shortest decimal text of float(v) that parses back to the same float ("157.336", "-0.5", "12").
std::string float_text(double v);

// Whitespace-separated fields of a line (spaces, tabs, a trailing '\r').
std::vector<std::string_view> split_fields(std::string_view line);

// A finite decimal number within the float range (the label files' values are float32); throws
// Error "<where>: '<token>' is not a number" or "... is outside the float range ...".
double parse_number(std::string_view token, const std::string& where);

}  // namespace handforge::generator
