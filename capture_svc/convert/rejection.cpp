// JSON form of rejection reasons (report, resume markers).
#include "capture_svc/convert/rejection.hpp"

#include <cmath>
#include <limits>

namespace egomi::convert {
namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double number_or_nan(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

nlohmann::json to_json(const Reason& r) {
  return {{"code", r.code},   {"message", r.message}, {"value", number_or_null(r.value)},
          {"limit", number_or_null(r.limit)}, {"unit", r.unit}, {"where", r.where},
          {"at_s", number_or_null(r.at_s)}};
}

Reason reason_from_json(const nlohmann::json& j) {
  Reason r;
  r.code = j.value("code", std::string());
  r.message = j.value("message", std::string());
  r.value = number_or_nan(j.value("value", nlohmann::json()));
  r.limit = number_or_nan(j.value("limit", nlohmann::json()));
  r.unit = j.value("unit", std::string());
  r.where = j.value("where", std::string());
  r.at_s = number_or_nan(j.value("at_s", nlohmann::json()));
  return r;
}

}  // namespace egomi::convert
