#include "annotator/web/annotate_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>

#include "annotator/web/bounded_http_server.h"
#include "annotator/web/fit_jobs.h"
#include "annotator/web/frame_store.h"
#include "annotator/web/path_guard.h"
#include "annotator/web/request_guard.h"
#include "annotator/web/static_assets.h"
#include "core/error.h"
#include "generator/dataset/dataset_verify.h"
#include "generator/formats/layout_io.h"
#include "render/hand/skeleton.h"
#include "render/image/image_io.h"

namespace handforge::annotator::web {

using nlohmann::json;

namespace {

// A request that is malformed (400) or names a path outside the dataset (403).
class BadRequest : public Error {
 public:
  using Error::Error;
};
class Forbidden : public Error {
 public:
  using Error::Error;
};
class NotFound : public Error {
 public:
  using Error::Error;
};
class TooLarge : public Error {
 public:
  using Error::Error;
};

// Messages may quote request bytes (a frame id from the URL) that are not UTF-8: replaced, so that
// writing the reply cannot fail.
std::string reply_text(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void send_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(reply_text(json{{"error", message}}), "application/json");
}

void send_json(httplib::Response& res, const json& j, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(reply_text(j), "application/json");
}

// The request body through httplib's content reader, which stops a chunked body at `limit` (httplib
// checks Content-Length against its payload limit, setting 413, but reads a chunked body whole).
std::string read_body(const httplib::ContentReader& reader, size_t limit, const httplib::Response& res) {
  std::string body;
  bool over = false;
  const bool complete = reader([&](const char* data, size_t size) {
    over = body.size() + size > limit;
    if (!over) body.append(data, size);
    return !over;
  });
  if (over || res.status == 413) throw TooLarge("request body: over the limit of " + std::to_string(limit) + " bytes");
  if (!complete) throw BadRequest("request body: incomplete, or a malformed chunked encoding");
  return body;
}

// Runs a handler, turning the errors it may throw into 4xx / 5xx replies with one-line messages.
template <class F>
void run_guarded(const F& f, httplib::Response& res) {
  try {
    f();
  } catch (const StaleVersion& e) {
    send_error(res, 409, e.what());
  } catch (const Conflict& e) {
    send_error(res, 409, e.what());
  } catch (const UnknownFrame& e) {
    send_error(res, 404, e.what());
  } catch (const NotFound& e) {
    send_error(res, 404, e.what());
  } catch (const Forbidden& e) {
    send_error(res, 403, e.what());
  } catch (const BadRequest& e) {
    send_error(res, 400, e.what());
  } catch (const TooLarge& e) {
    send_error(res, 413, e.what());
    res.set_header("Connection", "close");  // the rest of the body is not read
  } catch (const std::exception& e) {
    send_error(res, 500, e.what());
  }
}

template <class F>
httplib::Server::Handler guarded(F f) {
  return [f](const httplib::Request& req, httplib::Response& res) { run_guarded([&] { f(req, res); }, res); };
}

// The same for a handler of a request with a body: f(req, res, body), the body read within `limit`.
template <class F>
httplib::Server::HandlerWithContentReader guarded_body(size_t limit, F f) {
  return [f, limit](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    run_guarded([&] { f(req, res, read_body(reader, limit, res)); }, res);
  };
}

json body_object(const std::string& body) {
  json j;
  try {
    j = json::parse(body);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond double (1e999); the parser's own text
    // names its internals, the byte offset is what helps.
    const auto* p = dynamic_cast<const json::parse_error*>(&e);
    throw BadRequest("request body: not JSON, or a number out of range or text not UTF-8" +
                     (p ? " (at byte " + std::to_string(p->byte) + ")" : std::string()));
  }
  if (!j.is_object()) throw BadRequest("request body: expected a JSON object");
  return j;
}

uint64_t body_version(const json& j) {
  if (!j.contains("version") || !j["version"].is_number_unsigned())
    throw BadRequest("request body: version: expected the frame's version (an integer >= 0) the change was made on");
  return j["version"].get<uint64_t>();
}

FrameClicks clicks_from_body(const std::string& id, const json& j) {
  if (!j.contains("clicks") || !j["clicks"].is_array())
    throw BadRequest("request body: clicks: expected an array of {\"joint\", \"u\", \"v\", \"visible\"}");
  if (j["clicks"].size() > render::kJointCount)
    throw BadRequest("request body: clicks: " + std::to_string(j["clicks"].size()) + " entries, expected at most 21");
  try {
    FrameClicks c = parse_clicks_line(json{{"frame", id}, {"clicks", j["clicks"]}}.dump(), "request body");
    c.where = "frame " + id;
    return c;
  } catch (const Error& e) {
    throw BadRequest(e.what());
  }
}

const char* file_type(const std::string& path) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".png")) return "image/png";
  if (ends(".json")) return "application/json";
  if (ends(".jsonl")) return "application/x-ndjson";
  if (ends(".exr")) return "image/x-exr";
  return "application/octet-stream";
}

// HOST:PORT as a URL names the server ("[::1]:8080" for an IPv6 address).
std::string authority(const std::string& host, int port) {
  return (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

}  // namespace

void ServeOptions::validate() const {
  if (data.empty()) fail("--data", "required (a native dataset folder)");
  if (posedb.empty()) fail("--posedb", "required (a pose database: handforge posedb build)");
  if (host.empty()) fail("--host", "empty; expected an address to listen on, e.g. 127.0.0.1");
  if (port < 0 || port > 65535) fail("--port " + std::to_string(port), "expected 0..65535 (0 = any free port)");
  if (threads < 0) fail("--threads " + std::to_string(threads), "expected >= 0 (0 = all cores)");
  if (http_threads < 2 || http_threads > 256) fail("http_threads", "expected 2..256");
  if (http_queue < 0) fail("http_queue", "expected >= 0");
  if (!(request_seconds > 0.0 && request_seconds <= 3600.0)) fail("request_seconds", "expected > 0 and <= 3600");
  if (max_track_frames < 1) fail("--max-track " + std::to_string(max_track_frames), "expected >= 1");
}

struct AnnotateServer::Impl {
  ServeOptions options;
  FrameStore store;
  PathGuard guard;
  FitJobs jobs;
  BoundedHttpServer http;
  int port = 0;
  // Set once the port is bound: the Host and Origin the page uses name it (request_guard.h).
  std::optional<RequestGuard> access;
  const std::string token = random_token();

  // Decoded depth (uint16 mm bytes) of recently fetched frames: a frame fetch is a map lookup.
  std::mutex cache_mutex;
  std::map<std::string, std::shared_ptr<const std::string>> depth_cache;
  std::deque<std::string> cache_order;
  size_t cache_bytes = 0;
  static constexpr size_t kCacheLimit = 64u << 20;

  explicit Impl(const ServeOptions& o)
      : options(o),
        store(o.data),
        guard(o.data),
        jobs(store, FitJobOptions{o.posedb, o.threads, o.seed, o.max_track_frames, o.particles, o.generations,
                                  o.max_energy, o.max_depth_energy, o.max_click3d_mm, o.max_click2d_px,
                                  o.full_mesh_fit, o.foreground, o.foreground_name}),
        http(ConnectionLimits{o.http_threads, o.http_queue,
                              std::chrono::milliseconds(static_cast<int64_t>(o.request_seconds * 1000.0)),
                              std::chrono::milliseconds(2000), 1000}) {}

  std::shared_ptr<const std::string> depth_bytes(const FrameState& s) {
    {
      std::lock_guard lock(cache_mutex);
      if (auto it = depth_cache.find(s.frame.id); it != depth_cache.end()) return it->second;
    }
    const std::string& rel = s.frame.files.depth_noisy ? *s.frame.files.depth_noisy : s.frame.files.depth;
    std::filesystem::path path;
    try {
      path = guard.resolve(rel);
    } catch (const Error& e) {
      throw Forbidden(std::string("frame ") + s.frame.id + ": depth file " + e.what());
    }
    // The header first: a PNG claiming another size than the camera's is not decoded at all.
    const auto& camera = store.info().camera;
    generator::check_png_structure(generator::read_file_bytes(path.string()), rel, camera.width, camera.height, 16, 0);
    const cv::Mat1f depth = render::read_depth_png(path.string());
    const cv::Mat_<uint16_t> mm = render::depth_to_millimetres(depth, rel);
    auto bytes = std::make_shared<std::string>(reinterpret_cast<const char*>(mm.ptr()), mm.total() * sizeof(uint16_t));
    if (!mm.isContinuous()) fail(rel, "depth image not continuous");
    std::lock_guard lock(cache_mutex);
    if (depth_cache.emplace(s.frame.id, bytes).second) {
      cache_order.push_back(s.frame.id);
      cache_bytes += bytes->size();
      while (cache_bytes > kCacheLimit && cache_order.size() > 1) {
        cache_bytes -= depth_cache[cache_order.front()]->size();
        depth_cache.erase(cache_order.front());
        cache_order.pop_front();
      }
    }
    return bytes;
  }

  void send_image(httplib::Response& res, const std::string& bytes) {
    res.set_header("X-Width", std::to_string(store.info().camera.width));
    res.set_header("X-Height", std::to_string(store.info().camera.height));
    res.set_header("Cache-Control", "no-store");
    res.set_content(bytes, "application/octet-stream");
  }

  json dataset_json() const {
    const auto& c = store.info().camera;
    json joints = json::array();
    for (int j = 0; j < render::kJointCount; ++j) joints.push_back(std::string(render::joint_name(j)));
    return {{"data", store.data()},
            {"saves", store.folder()},
            {"clicks_file", store.clicks_path()},
            {"annotations_file", store.annotations_path()},
            {"posedb", options.posedb},
            {"camera", {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}}},
            {"joints", joints},
            {"frames", store.size()}};
  }

  uint64_t queue_job(const httplib::Request& req, const std::string& body, const std::string& kind) {
    const std::string id = req.matches[1];
    const uint64_t v = body_version(body_object(body));
    const FrameState s = store.get(id);
    if (v != s.version)
      throw StaleVersion("frame " + id + ": " + kind + " asked on version " + std::to_string(v) + ", but the frame is at version " +
                         std::to_string(s.version) + " (changed elsewhere): reload the frame");
    return jobs.submit(kind, id);
  }

  // The page with this run's token in place of index.html's placeholder (request_guard.h).
  std::string page_bytes(const std::string& path, const StaticAsset& a) const {
    std::string bytes(a.bytes);
    static constexpr std::string_view kPlaceholder = "HANDFORGE_TOKEN";
    if (path == "/" || path == "/index.html")
      if (const size_t at = bytes.find(kPlaceholder); at != std::string::npos) bytes.replace(at, kPlaceholder.size(), token);
    return bytes;
  }

  void routes() {
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      const auto why = access->refusal(req);
      if (!why) return httplib::Server::HandlerResponse::Unhandled;
      send_error(res, 403, *why);
      res.set_header("Connection", "close");  // a body, if any, is not read
      return httplib::Server::HandlerResponse::Handled;
    });
    for (const auto& [path, asset] : static_assets()) {
      const std::string bytes = page_bytes(path, asset);
      const std::string type = asset.content_type;
      http.Get(path, [bytes, type](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");  // the token changes with every run
        res.set_content(bytes, type.c_str());
      });
    }
    // Browsers ask for one; there is none (204 keeps their consoles free of 404s).
    http.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
    http.Get("/api/dataset", guarded([this](const httplib::Request&, httplib::Response& res) { send_json(res, dataset_json()); }));
    http.Get("/api/frames", guarded([this](const httplib::Request&, httplib::Response& res) { send_json(res, store.list()); }));
    http.Get(R"(/api/frames/([^/]+))", guarded([this](const httplib::Request& req, httplib::Response& res) {
               send_json(res, store.get(req.matches[1]).to_json());
             }));
    http.Get(R"(/api/frames/([^/]+)/depth)", guarded([this](const httplib::Request& req, httplib::Response& res) {
               send_image(res, *depth_bytes(store.get(req.matches[1])));
             }));
    http.Get(R"(/api/frames/([^/]+)/silhouette)", guarded([this](const httplib::Request& req, httplib::Response& res) {
               const FrameState s = store.get(req.matches[1]);
               if (!s.has_silhouette) throw NotFound("frame " + s.frame.id + ": not fitted yet, no silhouette");
               const cv::Mat1b m = render::read_label_png(store.silhouette_path(s.frame.id));
               send_image(res, std::string(reinterpret_cast<const char*>(m.ptr()), m.total()));
             }));
    const size_t limit = options.max_body_bytes;
    using Body = const std::string&;
    http.Put(R"(/api/frames/([^/]+)/clicks)", guarded_body(limit, [this](const httplib::Request& req, httplib::Response& res, Body text) {
               const std::string id = req.matches[1];
               store.get(id);  // 404 before 400
               const json body = body_object(text);
               const uint64_t v = body_version(body);
               const FrameClicks c = clicks_from_body(id, body);
               try {
                 store.set_clicks(id, v, c);
               } catch (const StaleVersion&) {
                 throw;
               } catch (const Error& e) {
                 throw BadRequest(e.what());  // clicks outside the image
               }
               send_json(res, store.get(id).to_json());
             }));
    http.Post(R"(/api/frames/([^/]+)/accept)", guarded_body(limit, [this](const httplib::Request& req, httplib::Response& res, Body text) {
                const std::string id = req.matches[1];
                store.get(id);
                const json body = body_object(text);
                const uint64_t v = body_version(body);
                if (body.contains("accepted") && !body["accepted"].is_boolean())
                  throw BadRequest("request body: accepted: expected true or false");
                store.set_accepted(id, v, body.value("accepted", true));
                send_json(res, store.get(id).to_json());
              }));
    http.Post(R"(/api/frames/([^/]+)/fit)", guarded_body(limit, [this](const httplib::Request& req, httplib::Response& res, Body text) {
                send_json(res, jobs.job(queue_job(req, text, "fit"))->to_json(), 202);
              }));
    http.Post(R"(/api/frames/([^/]+)/track)", guarded_body(limit, [this](const httplib::Request& req, httplib::Response& res, Body text) {
                send_json(res, jobs.job(queue_job(req, text, "track"))->to_json(), 202);
              }));
    http.Get(R"(/api/jobs/(\d{1,15}))", guarded([this](const httplib::Request& req, httplib::Response& res) {
               const auto j = jobs.job(std::stoull(req.matches[1]));
               if (!j) throw NotFound("job " + std::string(req.matches[1]) + ": no such job");
               send_json(res, j->to_json());
             }));
    http.Post(R"(/api/jobs/(\d{1,15})/cancel)", guarded_body(limit, [this](const httplib::Request& req, httplib::Response& res, Body) {
                const uint64_t n = std::stoull(req.matches[1]);
                if (!jobs.cancel(n)) throw NotFound("job " + std::string(req.matches[1]) + ": no such job");
                send_json(res, jobs.job(n)->to_json());
              }));
    http.Get(R"(/files/(.*))", guarded([this](const httplib::Request& req, httplib::Response& res) {
               const std::string rel = req.matches[1];
               std::filesystem::path p;
               try {
                 p = guard.resolve(rel);
               } catch (const Error& e) {
                 throw Forbidden(e.what());
               }
               if (!std::filesystem::is_regular_file(p)) throw NotFound(rel + ": no such file in the dataset");
               std::ifstream in(p, std::ios::binary);
               std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
               if (!in.good() && !in.eof()) fail(rel, "read error");
               res.set_content(bytes, file_type(rel));
             }));
    http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      send_error(res, res.status, res.status == 404 ? req.path + ": no such page or API route" : "request refused");
      return httplib::Server::HandlerResponse::Handled;
    }));
    http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
      std::string what = "internal error";
      try {
        if (ep) std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      send_error(res, 500, what);
    });
  }
};

AnnotateServer::AnnotateServer(const ServeOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(options);
  Impl& i = *impl_;
  // httplib's default sets SO_REUSEPORT, with which a second server binds a port that is in use and
  // the kernel splits the connections between the two: a taken port must be an error instead.
  // SO_REUSEADDR alone still allows restarting on a port whose old connections are in TIME_WAIT.
  i.http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  i.http.set_payload_max_length(options.max_body_bytes);
  i.routes();
  if (options.port == 0) {
    i.port = i.http.bind_to_any_port(options.host);
    if (i.port < 0) fail("--host " + options.host, "cannot listen on any port of this address");
  } else {
    if (!i.http.bind_to_port(options.host, options.port))
      fail("--port " + std::to_string(options.port),
           "cannot listen on " + options.host + ":" + std::to_string(options.port) +
               " (in use by another program, or not an address of this machine); choose another --port");
    i.port = options.port;
  }
  i.access.emplace(authority(options.host, i.port), i.token);
}

AnnotateServer::~AnnotateServer() {
  if (impl_) impl_->http.stop();
}

int AnnotateServer::port() const { return impl_->port; }

std::string AnnotateServer::url() const { return "http://" + authority(impl_->options.host, impl_->port) + "/"; }

std::string AnnotateServer::summary() const {
  const json l = impl_->store.list();
  std::string s = impl_->store.data() + ": " + std::to_string(l["total"].get<size_t>()) + " frames (";
  bool first = true;
  for (const char* k : {"accepted", "flagged", "fitted", "clicked", "new"}) {
    s += (first ? "" : ", ") + std::to_string(l["counts"][k].get<int>()) + " " + k;
    first = false;
  }
  return s + "), saving into " + impl_->store.folder() + "/";
}

void AnnotateServer::run() { impl_->http.listen_after_bind(); }

void AnnotateServer::stop() { impl_->http.stop(); }

std::string AnnotateServer::respond(std::string_view input) { return impl_->http.respond(input); }

}  // namespace handforge::annotator::web
