#include "annotator/web/annotate_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "annotator/web/fit_jobs.h"
#include "annotator/web/frame_store.h"
#include "annotator/web/path_guard.h"
#include "annotator/web/static_assets.h"
#include "core/error.h"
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

void send_error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(json{{"error", message}}.dump(), "application/json");
}

void send_json(httplib::Response& res, const json& j, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(), "application/json");
}

// Runs a handler, turning the errors it may throw into 4xx / 5xx replies with one-line messages.
template <class F>
httplib::Server::Handler guarded(F f) {
  return [f](const httplib::Request& req, httplib::Response& res) {
    try {
      f(req, res);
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
    } catch (const std::exception& e) {
      send_error(res, 500, e.what());
    }
  };
}

json body_object(const httplib::Request& req) {
  json j;
  try {
    j = json::parse(req.body);
  } catch (const json::parse_error& e) {
    throw BadRequest("request body: not JSON (" + std::string(e.what()) + ")");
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

}  // namespace

void ServeOptions::validate() const {
  if (data.empty()) fail("--data", "required (a native dataset folder)");
  if (posedb.empty()) fail("--posedb", "required (a pose database: handforge posedb build)");
  if (host.empty()) fail("--host", "empty; expected an address to listen on, e.g. 127.0.0.1");
  if (port < 0 || port > 65535) fail("--port " + std::to_string(port), "expected 0..65535 (0 = any free port)");
  if (threads < 0) fail("--threads " + std::to_string(threads), "expected >= 0 (0 = all cores)");
  if (http_threads < 2 || http_threads > 256) fail("http_threads", "expected 2..256");
  if (max_track_frames < 1) fail("--max-track " + std::to_string(max_track_frames), "expected >= 1");
}

struct AnnotateServer::Impl {
  ServeOptions options;
  FrameStore store;
  PathGuard guard;
  FitJobs jobs;
  httplib::Server http;
  int port = 0;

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
                                  o.full_mesh_fit, o.foreground, o.foreground_name}) {}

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

  uint64_t queue_job(const httplib::Request& req, const std::string& kind) {
    const std::string id = req.matches[1];
    const uint64_t v = body_version(body_object(req));
    const FrameState s = store.get(id);
    if (v != s.version)
      throw StaleVersion("frame " + id + ": " + kind + " asked on version " + std::to_string(v) + ", but the frame is at version " +
                         std::to_string(s.version) + " (changed elsewhere): reload the frame");
    return jobs.submit(kind, id);
  }

  void routes() {
    for (const auto& [path, asset] : static_assets()) {
      const StaticAsset a = asset;
      http.Get(path, [a](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-cache");
        res.set_content(std::string(a.bytes), a.content_type.c_str());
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
    http.Put(R"(/api/frames/([^/]+)/clicks)", guarded([this](const httplib::Request& req, httplib::Response& res) {
               const std::string id = req.matches[1];
               store.get(id);  // 404 before 400
               const json body = body_object(req);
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
    http.Post(R"(/api/frames/([^/]+)/accept)", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const std::string id = req.matches[1];
                store.get(id);
                const json body = body_object(req);
                const uint64_t v = body_version(body);
                if (body.contains("accepted") && !body["accepted"].is_boolean())
                  throw BadRequest("request body: accepted: expected true or false");
                store.set_accepted(id, v, body.value("accepted", true));
                send_json(res, store.get(id).to_json());
              }));
    http.Post(R"(/api/frames/([^/]+)/fit)", guarded([this](const httplib::Request& req, httplib::Response& res) {
                send_json(res, jobs.job(queue_job(req, "fit"))->to_json(), 202);
              }));
    http.Post(R"(/api/frames/([^/]+)/track)", guarded([this](const httplib::Request& req, httplib::Response& res) {
                send_json(res, jobs.job(queue_job(req, "track"))->to_json(), 202);
              }));
    http.Get(R"(/api/jobs/(\d{1,15}))", guarded([this](const httplib::Request& req, httplib::Response& res) {
               const auto j = jobs.job(std::stoull(req.matches[1]));
               if (!j) throw NotFound("job " + std::string(req.matches[1]) + ": no such job");
               send_json(res, j->to_json());
             }));
    http.Post(R"(/api/jobs/(\d{1,15})/cancel)", guarded([this](const httplib::Request& req, httplib::Response& res) {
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
  i.http.new_task_queue = [n = options.http_threads] { return new httplib::ThreadPool(static_cast<size_t>(n)); };
  // httplib's default sets SO_REUSEPORT, with which a second server binds a port that is in use and
  // the kernel splits the connections between the two: a taken port must be an error instead.
  // SO_REUSEADDR alone still allows restarting on a port whose old connections are in TIME_WAIT.
  i.http.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  i.http.set_payload_max_length(options.max_body_bytes);
  i.http.set_keep_alive_max_count(1000);
  i.http.set_keep_alive_timeout(2);
  i.http.set_read_timeout(5);
  i.http.set_write_timeout(5);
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
}

AnnotateServer::~AnnotateServer() {
  if (impl_) impl_->http.stop();
}

int AnnotateServer::port() const { return impl_->port; }

std::string AnnotateServer::url() const {
  const std::string& h = impl_->options.host;
  const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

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

}  // namespace handforge::annotator::web
