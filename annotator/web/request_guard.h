#pragma once
// Who may use the annotator server (docs/reliability.md, "Annotator server"). The server listens on
// loopback and has no login, so any web page the person visits could otherwise reach it: a simple
// cross-site POST needs no preflight, and a page whose name is rebound to 127.0.0.1 (DNS
// rebinding) reads and writes as if it were the annotator's own page. Every request must therefore
//   - name the server as it was started in Host (ADDRESS:PORT, as in the URL printed): a rebound
//     page sends its own name;
//   - carry the page's own Origin (http://ADDRESS:PORT) when it sends one, and always on a request
//     that changes something (browsers send Origin on every non-GET request, and on GET only
//     across origins);
//   - on the API and /files/, carry the token of this run (X-Handforge-Token), which only the
//     served page knows: it is embedded in index.html, which another origin cannot read.
#include <optional>
#include <string>

namespace httplib {
struct Request;
}

namespace handforge::annotator::web {

class RequestGuard {
 public:
  // `authority`: ADDRESS:PORT as clients name the server ("127.0.0.1:8080", "[::1]:8080").
  RequestGuard(std::string authority, std::string token);

  // Empty when the request may proceed; otherwise the one-line reason for its 403.
  std::optional<std::string> refusal(const httplib::Request& req) const;

  const std::string& token() const { return token_; }
  static constexpr const char* kTokenHeader = "X-Handforge-Token";

 private:
  std::string authority_, origin_, token_;
};

// 128 random bits from the system's random source, as 32 hex digits.
std::string random_token();

}  // namespace handforge::annotator::web
