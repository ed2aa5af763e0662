// The annotator server's request handling (annotator/web/annotate_server.h): the input is the bytes
// a client connection sends (one or more HTTP requests), answered by a server on a 3-frame dataset
// through AnnotateServer::respond(), with the routing, the access checks (request_guard.h), the
// body limits and every handler behind them. "@HOST@" and "@TOKEN@" in the input become this run's
// address and token, so that the seeds reach the handlers past the access checks.
#include <cstdlib>

#include "annotator/web/annotate_server.h"
#include "fuzz/fuzz_support.h"
#include "generator/batch/generate.h"
#include "generator/posedb/pose_database_build.h"
#include "generator/posedb/pose_database_file.h"

namespace {

using namespace handforge;

struct FuzzedServer {
  fuzz::Scratch scratch;
  std::unique_ptr<annotator::web::AnnotateServer> server;
  std::string host, token;

  FuzzedServer() {
    const std::string dir = scratch.reset().string();
    generator::GeneratorConfig c;
    c.count = 3;
    c.seed = 3;
    c.camera = "icvl";
    c.noise = "none";
    generator::GenerateOptions g;
    g.config = c;
    g.out = dir + "/data";
    g.threads = 1;
    g.progress = false;
    generator::generate(g);
    generator::PoseDatabaseOptions d;
    d.count = 64;
    d.seed = 2;
    generator::write_pose_database(generator::build_pose_database(d), dir + "/db.hfdb");
    annotator::web::ServeOptions o;
    o.data = g.out;
    o.posedb = dir + "/db.hfdb";
    o.port = 0;
    o.threads = 1;
    o.particles = 2;
    o.generations = 1;
    o.max_track_frames = 2;
    server = std::make_unique<annotator::web::AnnotateServer>(o);
    const std::string url = server->url();  // http://127.0.0.1:PORT/
    host = url.substr(7, url.size() - 8);
    const std::string page = server->respond("GET / HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n\r\n");
    const std::string marker = "name=\"handforge-token\" content=\"";
    const size_t at = page.find(marker);
    if (at == std::string::npos) std::abort();  // the page must carry the token
    token = page.substr(at + marker.size(), 32);
  }
};

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

FuzzedServer* fuzzed = nullptr;

}  // namespace

// The dataset is made before the first input, so that its time does not count against the
// per-input timeout.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static FuzzedServer s;
  fuzzed = &s;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string input(fuzz::as_text(data, size));
  replace_all(input, "@HOST@", fuzzed->host);
  replace_all(input, "@TOKEN@", fuzzed->token);
  fuzzed->server->respond(input);
  return 0;
}
