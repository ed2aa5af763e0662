#pragma once
// An httplib::Server no client can tie up (docs/reliability.md, "Annotator server"). httplib's own
// limits bound the wait for each next byte (read timeout), which a client sending one header line a
// second never reaches, and queue every accepted connection without limit. Here
//   - each request must arrive whole and its reply be taken within `request_deadline` (the first
//     one counted from the connection's accept, queueing included), else the connection is closed;
//     a keep-alive connection waits `idle` at most for its next request;
//   - connections beyond `workers` busy ones and `queue` waiting ones get 503 at once and are closed.
// So slow clients delay the others by about one deadline, however many they are, and never make
// the server accumulate sockets.
// respond() runs the same request handling on bytes in memory, for tests and the fuzzer
// (fuzz/server_fuzz.cpp).
#include <httplib.h>

#include <chrono>
#include <string>
#include <string_view>

namespace handforge::annotator::web {

struct ConnectionLimits {
  int workers = 16;                                  // connections served at once
  int queue = 64;                                    // accepted connections waiting for a worker
  std::chrono::milliseconds request_deadline{10000};  // one request read and its reply written
  std::chrono::milliseconds idle{2000};              // keep-alive wait for the next request
  int requests_per_connection = 1000;
};

class BoundedHttpServer : public httplib::Server {
 public:
  explicit BoundedHttpServer(const ConnectionLimits& limits);

  // The bytes a client connection sends in, the server's reply bytes out (every request in
  // `input`, as on one keep-alive connection).
  std::string respond(std::string_view input);

 private:
  bool process_and_close_socket(socket_t sock) override;

  ConnectionLimits limits_;
};

}  // namespace handforge::annotator::web
