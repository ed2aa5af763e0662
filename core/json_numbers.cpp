#include "core/json_numbers.h"

#include "core/error.h"
#include "core/number_text.h"

namespace handforge {

namespace {

void check(const nlohmann::json& j, const std::string& where, const std::string& field) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (!within_float_range(v))
      fail(where, field.empty() ? "value" : field,
           number_text(v) + ", expected a number within the float range (|x| <= " +
               number_text(std::numeric_limits<float>::max()) + ")");
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) check(value, where, field.empty() ? key : field + "." + key);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) check(j[i], where, field + "[" + std::to_string(i) + "]");
  }
}

}  // namespace

void require_float_range(const nlohmann::json& j, const std::string& where) { check(j, where, ""); }

}  // namespace handforge
