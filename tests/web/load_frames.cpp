// Load generator for `handforge annotate serve` (docs/PERFORMANCE.md, web server): fetches frames' depth at a
// fixed request rate from its own process, over loopback, and reports errors and latency
// percentiles as one JSON line.
//   web_load --host 127.0.0.1 --port P --frames ID,ID,... [--rate 1000] [--seconds 10]
//            [--connections 8] [--bytes N]
// Request k is due at start + k / rate and goes to frame k mod #frames (GET /api/frames/ID/depth);
// `connections` threads with one keep-alive connection each take the next due request. Latency is
// measured from the due time (so a server that falls behind is charged for the queueing too) and,
// separately, from the send. An error is a failed connection, a status other than 200, or a body
// of the wrong size (--bytes).
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p / 100.0 * static_cast<double>(v.size())));
  return v[k];
}

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "web_load: " << why
            << "\nusage: web_load --host H --port P --frames ID,... [--rate R] [--seconds S] [--connections C] [--bytes N]\n";
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string host = "127.0.0.1";
  int port = 0, connections = 8;
  double rate = 1000.0, seconds = 10.0;
  long long bytes = -1;
  std::vector<std::string> frames;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage(a + ": missing value");
    const std::string v = argv[++i];
    try {
      if (a == "--host") host = v;
      else if (a == "--port") port = std::stoi(v);
      else if (a == "--rate") rate = std::stod(v);
      else if (a == "--seconds") seconds = std::stod(v);
      else if (a == "--connections") connections = std::stoi(v);
      else if (a == "--bytes") bytes = std::stoll(v);
      else if (a == "--frames") {
        std::stringstream s(v);
        for (std::string id; std::getline(s, id, ',');) frames.push_back(id);
      } else usage("unknown option " + a);
    } catch (const std::exception&) {
      usage(a + " '" + v + "': not a number");
    }
  }
  if (port <= 0 || frames.empty() || rate <= 0 || seconds <= 0 || connections < 1) usage("--port and --frames are required");

  // The API answers only with the token of the page the server serves (annotator/web/request_guard.h).
  const auto page = httplib::Client(host, port).Get("/");
  const std::string marker = "name=\"handforge-token\" content=\"";
  const size_t at = page ? page->body.find(marker) : std::string::npos;
  if (at == std::string::npos) usage("no page with a token at " + host + ":" + std::to_string(port));
  const std::string token = page->body.substr(at + marker.size(), 32);

  const auto total = static_cast<uint64_t>(rate * seconds);
  std::atomic<uint64_t> next{0}, errors{0};
  std::mutex mutex;
  std::vector<double> from_due, from_send;
  std::string first_error;
  from_due.reserve(total);
  from_send.reserve(total);
  const auto start = Clock::now() + std::chrono::milliseconds(100);
  std::vector<std::thread> threads;
  for (int c = 0; c < connections; ++c)
    threads.emplace_back([&] {
      httplib::Client client(host, port);
      client.set_keep_alive(true);
      client.set_default_headers({{"X-Handforge-Token", token}});
      client.set_connection_timeout(5);
      client.set_read_timeout(10);
      std::vector<double> due_ms, send_ms;
      for (uint64_t k; (k = next++) < total;) {
        const auto due = start + std::chrono::nanoseconds(static_cast<int64_t>(1e9 * static_cast<double>(k) / rate));
        std::this_thread::sleep_until(due);
        const auto sent = Clock::now();
        const auto res = client.Get("/api/frames/" + frames[k % frames.size()] + "/depth");
        const auto done = Clock::now();
        std::string err;
        if (!res) err = "request failed: " + httplib::to_string(res.error());
        else if (res->status != 200) err = "HTTP " + std::to_string(res->status);
        else if (bytes >= 0 && static_cast<long long>(res->body.size()) != bytes)
          err = "body of " + std::to_string(res->body.size()) + " bytes, expected " + std::to_string(bytes);
        if (!err.empty()) {
          errors++;
          std::lock_guard lock(mutex);
          if (first_error.empty()) first_error = err;
          continue;
        }
        due_ms.push_back(std::chrono::duration<double, std::milli>(done - due).count());
        send_ms.push_back(std::chrono::duration<double, std::milli>(done - sent).count());
      }
      std::lock_guard lock(mutex);
      from_due.insert(from_due.end(), due_ms.begin(), due_ms.end());
      from_send.insert(from_send.end(), send_ms.begin(), send_ms.end());
    });
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  nlohmann::json out = {{"requests", total},
                        {"ok", from_due.size()},
                        {"errors", errors.load()},
                        {"first_error", first_error},
                        {"seconds", elapsed},
                        {"rate_requested", rate},
                        {"rate_achieved", static_cast<double>(from_due.size()) / elapsed},
                        {"connections", connections}};
  for (const auto& [name, v] : {std::pair<const char*, const std::vector<double>*>{"latency_ms", &from_due},
                                {"service_ms", &from_send}})
    out[name] = {{"p50", percentile(*v, 50)},   {"p90", percentile(*v, 90)},   {"p99", percentile(*v, 99)},
                 {"p99.9", percentile(*v, 99.9)}, {"max", v->empty() ? 0.0 : *std::max_element(v->begin(), v->end())}};
  std::cout << out.dump() << std::endl;
  return errors.load() == 0 ? 0 : 1;
}
