#include "annotator/web/request_guard.h"

#include <httplib.h>

#include <random>

namespace handforge::annotator::web {

namespace {

bool changes_state(const std::string& method) { return method != "GET" && method != "HEAD" && method != "OPTIONS"; }

bool needs_token(const std::string& path) { return path.rfind("/api/", 0) == 0 || path.rfind("/files/", 0) == 0; }

// Equal in time independent of where the strings differ (the token is a secret).
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

RequestGuard::RequestGuard(std::string authority, std::string token)
    : authority_(std::move(authority)), origin_("http://" + authority_), token_(std::move(token)) {}

std::optional<std::string> RequestGuard::refusal(const httplib::Request& req) const {
  if (req.get_header_value_count("Host") != 1 || req.get_header_value("Host") != authority_)
    return "Host: expected " + authority_ + " (open " + origin_ + "/, the address the server printed)";
  const bool has_origin = req.has_header("Origin");
  if (has_origin && (req.get_header_value_count("Origin") != 1 || req.get_header_value("Origin") != origin_))
    return "Origin: another site's page may not use the annotator (expected " + origin_ + ")";
  if (!has_origin && changes_state(req.method))
    return req.method + " without Origin: changes are accepted from the annotator's own page only (" + origin_ + ")";
  if (needs_token(req.path) && (req.get_header_value_count(kTokenHeader) != 1 ||
                                !same_secret(req.get_header_value(kTokenHeader), token_)))
    return std::string(kTokenHeader) + ": missing or wrong; the API answers the page served by this run of the server only (reload " +
           origin_ + "/)";
  return std::nullopt;
}

std::string random_token() {
  std::random_device source;  // /dev/urandom on Linux
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    const uint32_t bits = source();
    for (int k = 0; k < 8; ++k) token += kHex[(bits >> (4 * k)) & 15];
  }
  return token;
}

}  // namespace handforge::annotator::web
