#pragma once
// `handforge annotate serve`: the annotator's local web app (docs/annotator.md, docs/design.md §7). Serves the
// embedded page (static_assets.h) and a JSON API over one native dataset:
//   GET  /api/dataset                    camera, joint names, frame count, where saves go
//   GET  /api/frames                     every frame's id, status, version; counts per status
//   GET  /api/frames/ID                  one frame: clicks, fit (annotation record), status, version
//   GET  /api/frames/ID/depth            the depth the person clicks on: W x H uint16 little-endian
//                                        mm, row-major, 0 = missing (headers X-Width, X-Height)
//   GET  /api/frames/ID/silhouette       the fitted model's rendered silhouette: W x H uint8 (0 / 255)
//   PUT  /api/frames/ID/clicks           {"version": v, "clicks": [{"joint", "u", "v", "visible"}]}
//   POST /api/frames/ID/accept           {"version": v, "accepted": true | false}
//   POST /api/frames/ID/fit              {"version": v}: queues a fit (fit_jobs.h) -> {"job": n}
//   POST /api/frames/ID/track            {"version": v}: queues "track forward" -> {"job": n}
//   GET  /api/jobs/N, POST /api/jobs/N/cancel
//   GET  /files/PATH                     a file of the dataset folder (path_guard.h rules)
// Every change is saved before the reply (frame_store.h); a change on an outdated version gets 409
// with a message saying so. Malformed requests (bad JSON, numbers out of range, invalid UTF-8) get
// 400, unknown frames 404, paths outside the dataset 403, bodies over the limit 413 (chunked ones
// too, as soon as they pass it); a handler error is a 500 with a message, never a crash. Errors are
// JSON {"error": "one line"}.
// Only the page this run served may use the server: Host, Origin and the per-run token are checked
// on every request (request_guard.h; refused with 403), and no client can hold a worker for longer
// than the request deadline (bounded_http_server.h; docs/reliability.md, "Annotator server").
#include <memory>
#include <string>
#include <string_view>

#include "annotator/track/frame_annotator.h"

namespace handforge::annotator::web {

struct ServeOptions {
  std::string data;            // native dataset folder (saves go to DATA/annotate/)
  std::string posedb;          // pose database (`handforge posedb build`)
  std::string host = "127.0.0.1";  // loopback unless asked otherwise
  int port = 8080;             // 0 = any free port
  int threads = 0;             // fit engine threads, 0 = all cores
  int http_threads = 16;       // request threads (each open keep-alive connection holds one)
  int http_queue = 64;         // accepted connections waiting for a thread; more get 503 at once
  double request_seconds = 10.0;  // a request must arrive, and its reply be taken, within this
  size_t max_body_bytes = 1 << 20;  // larger request bodies get 413
  int max_track_frames = 100;  // frames one "track forward" fits at most
  uint64_t seed = 1;           // PSO seed
  int particles = 64, generations = 30;
  // Review thresholds of the fits (annotate fit's --max-energy ..., frame_annotator.h defaults).
  double max_energy = 40.0, max_depth_energy = 30.0, max_click3d_mm = 12.0, max_click2d_px = 10.0;
  bool full_mesh_fit = false;  // see FitJobOptions
  // Learned foreground before the blob (see FitJobOptions; `annotate serve --segment-model`).
  ForegroundFunction foreground;
  std::string foreground_name;
  void validate() const;       // throws Error naming the option
};

class AnnotateServer {
 public:
  // Opens the dataset and the pose database and binds the port; throws Error (one line naming the
  // option or file) when the dataset is not one, the database is unreadable, or the port is taken.
  explicit AnnotateServer(const ServeOptions& options);
  ~AnnotateServer();

  int port() const;          // the bound port (the chosen one for port 0)
  std::string url() const;   // http://HOST:PORT/
  std::string summary() const;  // "DATA: N frames (a accepted, f flagged, ...), saving into DATA/annotate"
  // Serves until stop() (from another thread or a signal watcher).
  void run();
  void stop();
  // The reply bytes to the request bytes `input`, handled as on one connection but without a socket
  // (fuzz/server_fuzz.cpp; bounded_http_server.h).
  std::string respond(std::string_view input);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handforge::annotator::web
