// The annotator's web server (docs/annotator.md, browser UI): requests outside the dataset are refused,
// malformed or oversized requests get 4xx and the server keeps serving, versioned saves refuse a
// stale save with a clear message, saves persist across a restart in the engine's formats, fits run
// in the background while frames stay fast, and a second process fetching 1,000 frames/s for 10 s
// gets no errors. The browser side is tests/web/annotate_ui.test.mjs.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include <gtest/gtest.h>

#include <functional>

#include <atomic>

#include "annotator/click/click_file.h"
#include "annotator/track/annotation_record.h"
#include "annotator/web/annotate_server.h"
#include "annotator/web/frame_store.h"
#include "annotator/web/path_guard.h"
#include "generator/batch/generate.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/posedb/pose_database_build.h"
#include "generator/posedb/pose_database_file.h"
#include "render/hand/skeleton.h"
#include "render/image/image_io.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::annotator::web {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using handforge::testing::TempDir;

// A 3-frame synthetic sequence (clean depth, background plane) and a small pose database, made once.
struct WebFixture {
  std::string root, data, posedb;
};

const WebFixture& web_fixture() {
  static const WebFixture f = [] {
    WebFixture w;
    w.root = (fs::temp_directory_path() / ("handforge_web_fixture_" + std::to_string(::getpid()))).string();
    fs::remove_all(w.root);
    fs::create_directories(w.root);
    generator::GeneratorConfig c;
    c.count = 3;
    c.seed = 3;
    c.camera = "icvl";
    c.noise = "none";
    c.sampling.shape.left_fraction = 0.0;
    c.sampling.placement.distance_m = {0.5, 0.55};
    c.sampling.view.pitch_deg = {-20, 20};
    c.sampling.view.yaw_deg = {-30, 30};
    c.sampling.background.probability = 1.0;
    c.sampling.background.gap_m = {0.15, 0.3};
    c.sampling.sequence.enabled = true;
    c.sampling.sequence.frames = 3;
    generator::GenerateOptions g;
    g.config = c;
    g.out = w.root + "/data";
    g.threads = 1;
    g.progress = false;
    generator::generate(g);
    w.data = g.out;
    generator::PoseDatabaseOptions d;
    d.count = 8192;
    d.seed = 2;
    w.posedb = w.root + "/db.hfdb";
    generator::write_pose_database(generator::build_pose_database(d), w.posedb);
    std::atexit([] {
      fs::remove_all(fs::temp_directory_path() / ("handforge_web_fixture_" + std::to_string(::getpid())));
    });
    return w;
  }();
  return f;
}

// A private copy of the fixture dataset (saves go into it).
std::string web_dataset_copy(const TempDir& dir) {
  const std::string data = dir / "data";
  fs::copy(web_fixture().data, data, fs::copy_options::recursive);
  return data;
}

// The token a page served at 127.0.0.1:port carries (request_guard.h), as the page's script reads it.
std::string web_page_token(int port) {
  const auto page = httplib::Client("127.0.0.1", port).Get("/");
  const std::string marker = "name=\"handforge-token\" content=\"";
  const size_t at = page ? page->body.find(marker) : std::string::npos;
  return at == std::string::npos ? std::string() : page->body.substr(at + marker.size(), 32);
}

// A server on a free loopback port, serving on its own thread until destroyed.
struct WebRunning {
  std::unique_ptr<AnnotateServer> server;
  std::thread thread;
  explicit WebRunning(const std::string& data, int particles = 64, const std::function<void(ServeOptions&)>& tune = {}) {
    ServeOptions o;
    o.data = data;
    o.posedb = web_fixture().posedb;
    o.port = 0;
    o.particles = particles;
    o.threads = 1;
    if (tune) tune(o);
    server = std::make_unique<AnnotateServer>(o);
    thread = std::thread([this] { server->run(); });
    for (int i = 0; i < 200; ++i) {
      token = web_page_token(server->port());
      auto r = client().Get("/api/dataset");
      if (r && r->status == 200) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "the server did not answer";
  }
  ~WebRunning() {
    server->stop();
    thread.join();
  }
  // A client as the served page is: its Origin and token on every request.
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server->port());
    c.set_read_timeout(30);
    c.set_default_headers({{"Origin", origin()}, {"X-Handforge-Token", token}});
    return c;
  }
  std::string origin() const { return "http://127.0.0.1:" + std::to_string(server->port()); }
  std::string token;
};

// Sends `request` on a new loopback connection, then reads the reply until the server closes the
// connection or `wait_ms` pass without data.
std::string web_raw_exchange(int port, const std::string& request, int wait_ms = 3000) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  for (size_t sent = 0; sent < request.size();) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server stopped reading (and may have replied)
    sent += static_cast<size_t>(n);
  }
  timeval tv{wait_ms / 1000, (wait_ms % 1000) * 1000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) reply.append(buf, static_cast<size_t>(n));
  ::close(fd);
  return reply;
}

int web_status(const httplib::Result& r) { return r ? r->status : -1; }
json web_body(const httplib::Result& r) { return r ? json::parse(r->body) : json(); }

json web_truth_clicks(const std::string& data, int frame) {
  generator::DatasetReader reader(data);
  generator::DatasetFrame f;
  for (int i = 0; i <= frame; ++i) reader.next(f);
  json clicks = json::array();
  for (int j = 0; j < render::kJointCount; ++j)
    clicks.push_back({{"joint", std::string(render::joint_name(j))},
                      {"u", f.joints->uvd[j].x()},
                      {"v", f.joints->uvd[j].y()},
                      {"visible", (*f.joints->visible)[j]}});
  return clicks;
}

TEST(WebPathGuard, RefusesPathsOutsideTheFolder) {
  TempDir dir;
  fs::create_directories(dir.path / "root/depth");
  std::ofstream(dir.path / "root/depth/a.png") << "x";
  std::ofstream(dir.path / "secret.txt") << "secret";
  fs::create_directory_symlink("/etc", dir.path / "root/etc_link");
  fs::create_symlink(dir.path / "secret.txt", dir.path / "root/depth/out.png");
  fs::create_directory_symlink(dir.path / "root/depth", dir.path / "root/inside_link");
  const PathGuard guard((dir.path / "root").string());
  EXPECT_EQ(guard.resolve("depth/a.png"), fs::canonical(dir.path / "root/depth/a.png"));
  EXPECT_EQ(guard.resolve("inside_link/a.png"), fs::canonical(dir.path / "root/depth/a.png"));  // a link that stays inside
  EXPECT_EQ(guard.resolve("depth/missing.png"), fs::canonical(dir.path / "root") / "depth/missing.png");
  const std::pair<const char*, const char*> refused[] = {
      {"../secret.txt", "'..' component"},        {"depth/../../secret.txt", "'..' component"},
      {"/etc/passwd", "absolute path"},           {"etc_link/passwd", "leaves the dataset folder"},
      {"depth/out.png", "leaves the dataset folder"}, {"", "expected a path relative"},
      {"depth\\a.png", "backslash"},
  };
  for (const auto& [path, why] : refused) {
    const std::string e = handforge::testing::error_of([&, &p = path] { guard.resolve(p); });
    EXPECT_NE(e.find(why), std::string::npos) << path << ": " << e;
  }
  EXPECT_NE(handforge::testing::error_of([&] { guard.resolve(std::string("a\0b", 3)); }).find("control character"),
            std::string::npos);
}

TEST(WebServer, RefusesRequestsOutsideTheDataset) {
  TempDir dir;
  const std::string data = web_dataset_copy(dir);
  std::ofstream(dir / "outside.txt") << "not yours";
  fs::create_directory_symlink("/etc", data + "/etc_link");
  fs::create_symlink(dir / "outside.txt", data + "/outside_link.txt");
  // A frame whose depth file is a symlink out of the dataset.
  fs::copy_file(data + "/depth/00000001.png", dir / "elsewhere.png");
  fs::remove(data + "/depth/00000001.png");
  fs::create_symlink(dir / "elsewhere.png", data + "/depth/00000001.png");
  const WebRunning s(data);
  auto c = s.client();
  EXPECT_EQ(web_status(c.Get("/files/dataset.json")), 200);
  EXPECT_EQ(web_status(c.Get("/files/depth/00000000.png")), 200);
  for (const char* path : {"/files/../outside.txt", "/files/%2e%2e/outside.txt", "/files/depth/%2e%2e/%2e%2e/outside.txt",
                           "/files//etc/passwd", "/files/%2Fetc%2Fpasswd", "/files/etc_link/passwd",
                           "/files/outside_link.txt"}) {
    const auto r = c.Get(path);
    EXPECT_EQ(web_status(r), 403) << path;
    if (r) {
      EXPECT_EQ(r->body.find("not yours"), std::string::npos) << path;
      EXPECT_TRUE(web_body(r).contains("error")) << path;
    }
  }
  const auto depth = c.Get("/api/frames/00000001/depth");
  EXPECT_EQ(web_status(depth), 403);
  EXPECT_NE(web_body(depth)["error"].get<std::string>().find("leaves the dataset folder"), std::string::npos);
  EXPECT_EQ(web_status(c.Get("/api/frames/00000000/depth")), 200);
  EXPECT_EQ(web_status(c.Get("/api/frames/..%2F..%2Fetc/depth")), 404);
  EXPECT_EQ(web_status(c.Get("/files/no/such/file.png")), 404);
}

TEST(WebServer, MalformedAndOversizedRequestsGet4xx) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir));
  auto c = s.client();
  const std::string f = "/api/frames/00000000";
  const std::pair<std::string, std::string> puts[] = {
      {"garbage", "not JSON"},
      {"[1, 2]", "expected a JSON object"},
      {R"({"clicks": []})", "version"},
      {R"({"version": -1, "clicks": []})", "version"},
      {R"({"version": "0", "clicks": []})", "version"},
      {R"({"version": 0})", "clicks"},
      {R"({"version": 0, "clicks": {}})", "clicks"},
      {R"({"version": 0, "clicks": [{"joint": "indx_tip", "u": 1, "v": 2, "visible": true}]})", "indx_tip"},
      {R"({"version": 0, "clicks": [{"joint": "wrist", "u": 400, "v": 2, "visible": true}]})", "outside"},
      {R"({"version": 0, "clicks": [{"joint": "wrist", "u": 1, "visible": true}]})", ""},
      {R"({"version": 0, "clicks": [{"joint": 0, "u": 1, "v": 1, "visible": true}, {"joint": 0, "u": 1, "v": 1, "visible": true}]})", ""},
  };
  for (const auto& [body, needle] : puts) {
    const auto r = c.Put(f + "/clicks", body, "application/json");
    EXPECT_EQ(web_status(r), 400) << body;
    if (r) {
      EXPECT_NE(web_body(r)["error"].get<std::string>().find(needle), std::string::npos) << body << " -> " << r->body;
    }
  }
  EXPECT_EQ(web_status(c.Post(f + "/accept", R"({"version": 0, "accepted": "yes"})", "application/json")), 400);
  EXPECT_EQ(web_status(c.Post(f + "/accept", R"({"version": 0})", "application/json")), 409);  // nothing to accept
  EXPECT_EQ(web_status(c.Post(f + "/fit", "{", "application/json")), 400);
  EXPECT_EQ(web_status(c.Put("/api/frames/99999999/clicks", R"({"version": 0, "clicks": []})", "application/json")), 404);
  EXPECT_EQ(web_status(c.Get("/api/frames/99999999")), 404);
  EXPECT_EQ(web_status(c.Get("/api/jobs/12345")), 404);
  EXPECT_EQ(web_status(c.Get("/api/jobs/123456789012345678901234567890")), 404);
  EXPECT_EQ(web_status(c.Get("/api/nothing")), 404);
  EXPECT_EQ(web_status(c.Delete(f)), 404);
  // Oversized body: 2 MB against the 1 MB limit.
  const std::string huge = R"({"version": 0, "clicks": [], "pad": ")" + std::string(2 << 20, 'x') + "\"}";
  EXPECT_EQ(web_status(c.Put(f + "/clicks", huge, "application/json")), 413);
  // Oversized URI and garbage on a raw socket.
  EXPECT_GE(web_status(c.Get("/api/frames/" + std::string(20000, 'a'))), 400);
  for (const std::string& raw : {std::string("GARBAGE\r\n\r\n"), std::string("GET /api/frames HTTP/9.9\r\nContent-Length: -5\r\n\r\n"),
                                 std::string("\x00\xff\xfe\r\n\r\n", 7)}) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(s.server->port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_EQ(::send(fd, raw.data(), raw.size(), 0), static_cast<ssize_t>(raw.size()));
    char buf[256] = {};
    const ssize_t n = ::recv(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    if (n > 12) {
      EXPECT_EQ(std::string(buf, 9), "HTTP/1.1 ") << buf;
      EXPECT_EQ(buf[9], '4') << buf;
    }
  }
  // Still serving, and nothing was saved by the refused requests.
  const auto r = c.Get(f);
  ASSERT_EQ(web_status(r), 200);
  EXPECT_EQ(web_body(r)["version"], 0);
  EXPECT_EQ(web_body(r)["clicks"].size(), 0u);
}

TEST(WebServer, StaleSavesAreRefused) {
  TempDir dir;
  const std::string data = web_dataset_copy(dir);
  const WebRunning s(data);
  auto a = s.client(), b = s.client();
  const std::string f = "/api/frames/00000002";
  ASSERT_EQ(web_body(a.Get(f))["version"], 0);
  ASSERT_EQ(web_body(b.Get(f))["version"], 0);
  const json mine = {{"version", 0}, {"clicks", {{{"joint", "wrist"}, {"u", 100.0}, {"v", 120.0}, {"visible", true}}}}};
  const json theirs = {{"version", 0}, {"clicks", {{{"joint", "wrist"}, {"u", 10.0}, {"v", 20.0}, {"visible", false}}}}};
  const auto ra = a.Put(f + "/clicks", mine.dump(), "application/json");
  ASSERT_EQ(web_status(ra), 200);
  EXPECT_EQ(web_body(ra)["version"], 1);
  const auto rb = b.Put(f + "/clicks", theirs.dump(), "application/json");
  ASSERT_EQ(web_status(rb), 409);
  EXPECT_EQ(web_body(rb)["error"],
            "frame 00000002: clicks made on version 0, but the frame is at version 1 (changed elsewhere since you loaded it): "
            "reload the frame and redo the change");
  EXPECT_EQ(web_status(b.Post(f + "/accept", R"({"version": 0})", "application/json")), 409);
  EXPECT_EQ(web_status(b.Post(f + "/fit", R"({"version": 0})", "application/json")), 409);
  // The first save stands, on disk too.
  const auto now = web_body(b.Get(f));
  EXPECT_EQ(now["clicks"][0]["u"], 100.0);
  const auto saved = read_clicks_file(data + "/annotate/clicks.jsonl");
  ASSERT_EQ(saved.size(), 1u);
  EXPECT_EQ(saved[0].joints[0]->u, 100.0);
  // Eight clients saving version 1 at once: exactly one wins.
  std::vector<std::thread> threads;
  std::atomic<int> ok{0}, stale{0};
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&, i] {
      json body = {{"version", 1}, {"clicks", {{{"joint", "wrist"}, {"u", 50.0 + i}, {"v", 60.0}, {"visible", true}}}}};
      const int st = web_status(s.client().Put(f + "/clicks", body.dump(), "application/json"));
      if (st == 200) ok++;
      if (st == 409) stale++;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 1);
  EXPECT_EQ(stale.load(), 7);
  const auto last = web_body(a.Get(f));
  EXPECT_EQ(last["version"], 2);
  EXPECT_EQ(read_clicks_file(data + "/annotate/clicks.jsonl")[0].joints[0]->u, last["clicks"][0]["u"].get<double>());
}

TEST(WebServer, FitsInTheBackgroundAndEverythingPersists) {
  TempDir dir;
  const std::string data = web_dataset_copy(dir);
  const std::string f = "/api/frames/00000000";
  json frame_before;
  {
    const WebRunning s(data);
    auto c = s.client();
    const json clicks = web_truth_clicks(data, 0);
    ASSERT_EQ(web_status(c.Put(f + "/clicks", json{{"version", 0}, {"clicks", clicks}}.dump(), "application/json")), 200);
    auto job = c.Post(f + "/fit", R"({"version": 1})", "application/json");
    ASSERT_EQ(web_status(job), 202);
    const uint64_t id = web_body(job)["id"];
    // A second job waits behind the first and can be cancelled before it starts.
    const auto queued = c.Post(f + "/fit", R"({"version": 1})", "application/json");
    ASSERT_EQ(web_status(queued), 202);
    const uint64_t second = web_body(queued)["id"];
    const auto cancelled = c.Post("/api/jobs/" + std::to_string(second) + "/cancel", "{}", "application/json");
    ASSERT_EQ(web_status(cancelled), 200);
    EXPECT_EQ(web_body(cancelled)["state"], "cancelled");
    // Frames are served while the fit runs on the worker: counted, not timed (their latency is
    // web_load's measurement, docs/PERFORMANCE.md "Annotator web server"). A fetch that waited for
    // the fit would see it done, and `during` would stay 0.
    int during = 0;
    for (;;) {
      const auto d = c.Get("/api/frames/00000001/depth");
      ASSERT_EQ(web_status(d), 200);
      EXPECT_EQ(d->body.size(), 320u * 240u * 2u);
      const json j = web_body(c.Get("/api/jobs/" + std::to_string(id)));
      if (j["state"] != "queued" && j["state"] != "running") {
        ASSERT_EQ(j["state"], "done") << j.dump();
        break;
      }
      ++during;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_GT(during, 5);
    const json fitted = web_body(c.Get(f));
    ASSERT_TRUE(fitted["annotation"].is_object());
    EXPECT_TRUE(fitted["silhouette"].get<bool>());
    const auto sil = c.Get(f + "/silhouette");
    ASSERT_EQ(web_status(sil), 200);
    EXPECT_EQ(sil->body.size(), 320u * 240u);
    EXPECT_GT(std::count(sil->body.begin(), sil->body.end(), '\xff'), 500);
    // Within 10 mm of the truth (exact clicks on a clean frame).
    generator::DatasetReader reader(data);
    generator::DatasetFrame truth;
    reader.next(truth);
    double err = 0.0;
    for (int j = 0; j < render::kJointCount; ++j) {
      const auto& p = fitted["annotation"]["xyz_m"][j];
      err += (Eigen::Vector3d(p[0], p[1], p[2]) - truth.joints->xyz_m[j]).norm() * 1000.0 / render::kJointCount;
    }
    EXPECT_LT(err, 10.0);
    const auto acc = c.Post(f + "/accept", json{{"version", fitted["version"]}}.dump(), "application/json");
    ASSERT_EQ(web_status(acc), 200);
    frame_before = web_body(acc);
    EXPECT_EQ(frame_before["status"], "accepted");
    // An accepted frame is not refitted behind the person's back.
    const auto refit = c.Post(f + "/fit", json{{"version", frame_before["version"]}}.dump(), "application/json");
    const uint64_t refit_id = web_body(refit)["id"];
    json rj;
    do {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      rj = web_body(c.Get("/api/jobs/" + std::to_string(refit_id)));
    } while (rj["state"] == "queued" || rj["state"] == "running");
    EXPECT_EQ(rj["state"], "failed");
    EXPECT_NE(rj["message"].get<std::string>().find("accepted"), std::string::npos);
  }
  // The engine's formats, no temporary left.
  const auto records = read_annotations(data + "/annotate/annotations.jsonl");
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].frame, "00000000");
  EXPECT_TRUE(fs::exists(data + "/annotate/" + *records[0].labels));
  ASSERT_EQ(read_clicks_file(data + "/annotate/clicks.jsonl").size(), 1u);
  for (const auto& e : fs::recursive_directory_iterator(data + "/annotate"))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  // A new server on the same folder shows the same state.
  const WebRunning again(data);
  const json after = web_body(again.client().Get(f));
  EXPECT_EQ(after, frame_before);
  const json list = web_body(again.client().Get("/api/frames"));
  EXPECT_EQ(list["counts"]["accepted"], 1);
  EXPECT_EQ(list["total"], 3);
}

// 10,000 fetches over 8 connections of a second process, each answered in full. The rate they reach
// (the goal: 1,000 per second) is a measurement, web_load's in docs/PERFORMANCE.md "Annotator web
// server", not a check: a sanitized or loaded run is slower and no less correct.
TEST(WebServer, TenThousandFrameFetchesFromAnotherProcessAllSucceed) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir));
  const std::string out = dir / "load.json";
  const std::string cmd = std::string(HANDFORGE_WEB_LOAD) + " --port " + std::to_string(s.server->port()) +
                          " --frames 00000000,00000001,00000002 --rate 1000 --seconds 10 --connections 8 --bytes " +
                          std::to_string(320 * 240 * 2) + " > " + out;
  const int rc = std::system(cmd.c_str());
  const std::string text = handforge::testing::slurp(out);
  std::cout << "web_load: " << text;
  ASSERT_FALSE(text.empty());
  const json r = json::parse(text);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(r["errors"], 0) << r["first_error"];
  EXPECT_EQ(r["ok"], 10000);
}

// `annotate serve --segment-model`: the learned foreground reaches the server's fits. One that keeps
// no pixel leaves no hand, which the fit flags.
TEST(WebServer, TheLearnedForegroundReachesTheFits) {
  TempDir dir;
  const std::string data = web_dataset_copy(dir);
  auto calls = std::make_shared<std::atomic<int>>(0);
  const WebRunning s(data, 8, [calls](ServeOptions& o) {
    o.generations = 2;
    o.foreground = [calls](const cv::Mat1f& depth, const render::CameraIntrinsics&) {
      ++*calls;
      return cv::Mat1f(depth.size(), 0.0f);
    };
    o.foreground_name = "nothing";
  });
  auto c = s.client();
  const std::string f = "/api/frames/00000000";
  ASSERT_EQ(web_status(c.Put(f + "/clicks", json{{"version", 0}, {"clicks", web_truth_clicks(data, 0)}}.dump(), "application/json")), 200);
  const uint64_t id = web_body(c.Post(f + "/fit", R"({"version": 1})", "application/json"))["id"];
  json j;
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    j = web_body(c.Get("/api/jobs/" + std::to_string(id)));
  } while (j["state"] == "queued" || j["state"] == "running");
  EXPECT_GT(calls->load(), 0);
  const json fitted = web_body(c.Get(f));
  ASSERT_TRUE(fitted["annotation"].is_object()) << j.dump();
  const json flags = fitted["annotation"]["flags"];
  EXPECT_NE(std::find(flags.begin(), flags.end(), kFlagSmallHand), flags.end()) << flags.dump();
}

// docs/reliability.md, "Annotator server": another site's page, a DNS-rebound name, or a client
// without this run's token gets 403 and changes nothing.
TEST(WebServerAccess, OnlyThePageOfThisRunIsAnswered) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir));
  const int port = s.server->port();
  ASSERT_EQ(s.token.size(), 32u);
  EXPECT_EQ(s.token.find_first_not_of("0123456789abcdef"), std::string::npos) << s.token;
  const std::string f = "/api/frames/00000000";
  const std::string accept = R"({"version": 0, "accepted": true})";
  const std::string clicks = R"({"version": 0, "clicks": [{"joint": "wrist", "u": 10, "v": 20, "visible": true}]})";
  auto bare = [&] {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10);
    return c;
  };
  // No token: reads and writes refused; the page itself is served.
  EXPECT_EQ(web_status(bare().Get("/api/dataset")), 403);
  EXPECT_EQ(web_status(bare().Get(f + "/depth")), 403);
  EXPECT_EQ(web_status(bare().Get("/files/dataset.json")), 403);
  EXPECT_EQ(web_status(bare().Get("/")), 200);
  // A cross-site form post carries the attacker's Origin and no token.
  {
    auto c = bare();
    c.set_default_headers({{"Origin", "http://evil.example"}});
    const auto r = c.Put(f + "/clicks", clicks, "text/plain");
    EXPECT_EQ(web_status(r), 403);
    EXPECT_NE(web_body(r)["error"].get<std::string>().find("Origin"), std::string::npos);
  }
  // The right token but another Origin, or none on a change; a wrong token with the right Origin.
  for (const httplib::Headers& h : {httplib::Headers{{"Origin", "http://evil.example"}, {"X-Handforge-Token", s.token}},
                                    httplib::Headers{{"Origin", "null"}, {"X-Handforge-Token", s.token}},
                                    httplib::Headers{{"X-Handforge-Token", s.token}},
                                    httplib::Headers{{"Origin", s.origin()}, {"X-Handforge-Token", std::string(32, '0')}},
                                    httplib::Headers{{"Origin", s.origin()}}}) {
    auto c = bare();
    c.set_default_headers(h);
    EXPECT_EQ(web_status(c.Post(f + "/accept", accept, "application/json")), 403);
    EXPECT_EQ(web_status(c.Put(f + "/clicks", clicks, "application/json")), 403);
    EXPECT_EQ(web_status(c.Post(f + "/fit", R"({"version": 0})", "application/json")), 403);
  }
  // A page on another name resolving to 127.0.0.1 (DNS rebinding) sends its own Host: not even the
  // page (which holds the token) is served to it.
  for (const std::string& host : {"evil.example:" + std::to_string(port), std::string("localhost.evil.example"), std::string("127.0.0.1")}) {
    auto c = bare();
    c.set_default_headers({{"Host", host}, {"X-Handforge-Token", s.token}});
    const auto page = c.Get("/");
    EXPECT_EQ(web_status(page), 403) << host;
    if (page) {
      EXPECT_EQ(page->body.find(s.token), std::string::npos) << host;
    }
    EXPECT_EQ(web_status(c.Get("/api/frames")), 403) << host;
  }
  // Nothing was changed; the page's own requests work; another run has another token.
  EXPECT_EQ(web_body(s.client().Get(f))["version"], 0);
  EXPECT_EQ(web_status(s.client().Put(f + "/clicks", clicks, "application/json")), 200);
  TempDir other;
  const WebRunning t(web_dataset_copy(other));
  EXPECT_NE(t.token, s.token);
}

TEST(WebServerLimits, ChunkedBodiesStopAtTheLimit) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir));
  const std::string f = "/api/frames/00000000";
  // A valid 3 MB body in 64 KB chunks, against the 1 MB limit.
  std::string request = "PUT " + f + "/clicks HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.server->port()) +
                        "\r\nOrigin: " + s.origin() + "\r\nX-Handforge-Token: " + s.token +
                        "\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n";
  std::string body = R"({"version": 0, "clicks": [], "pad": ")" + std::string(3 << 20, 'x') + "\"}";
  for (size_t at = 0; at < body.size(); at += 65536) {
    const std::string chunk = body.substr(at, 65536);
    char size[32];
    std::snprintf(size, sizeof size, "%zx\r\n", chunk.size());
    request += size + chunk + "\r\n";
  }
  request += "0\r\n\r\n";
  const std::string reply = web_raw_exchange(s.server->port(), request);
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 413") << reply.substr(0, 200);
  EXPECT_NE(reply.find("over the limit of 1048576 bytes"), std::string::npos) << reply.substr(0, 300);
  EXPECT_EQ(web_body(s.client().Get(f))["version"], 0);  // nothing saved
  // A small chunked body is read as usual.
  const std::string small = R"({"version": 0, "clicks": [{"joint": "wrist", "u": 10, "v": 20, "visible": true}]})";
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", small.size());
  const std::string ok = web_raw_exchange(
      s.server->port(), "PUT " + f + "/clicks HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.server->port()) +
                            "\r\nOrigin: " + s.origin() + "\r\nX-Handforge-Token: " + s.token +
                            "\r\nConnection: close\r\nTransfer-Encoding: chunked\r\n\r\n" + size + small + "\r\n0\r\n\r\n");
  EXPECT_EQ(ok.substr(0, 12), "HTTP/1.1 200") << ok.substr(0, 300);
}

// 20 clients each sending a header line every 100 ms (more clients than request threads) delay a
// normal request by one request deadline at most; connections beyond the threads and the queue get
// 503 at once.
TEST(WebServerLimits, SlowClientsDoNotHoldTheWorkers) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir), 64, [](ServeOptions& o) {
    o.http_threads = 4;
    o.http_queue = 32;
    o.request_seconds = 1.0;
  });
  std::atomic<bool> stop{false};
  std::atomic<int> cut{0};
  std::vector<std::thread> slow;
  for (int i = 0; i < 20; ++i)
    slow.emplace_back([&] {
      const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in addr{};
      addr.sin_family = AF_INET;
      addr.sin_port = htons(static_cast<uint16_t>(s.server->port()));
      addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
        std::string line = "GET /api/frames HTTP/1.1\r\n";
        while (!stop && ::send(fd, line.data(), line.size(), MSG_NOSIGNAL) > 0) {
          line = "X-Slow: 1\r\n";
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        if (!stop) cut++;  // the server closed the connection
      }
      ::close(fd);
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  auto c = s.client();
  c.set_read_timeout(10);
  EXPECT_EQ(web_status(c.Get("/api/dataset")), 200);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 3.0) << "a request behind 20 slow clients";
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  stop = true;
  for (auto& t : slow) t.join();
  EXPECT_EQ(cut.load(), 20) << "slow connections still open after twice the request deadline";
}

TEST(WebServerLimits, ConnectionsBeyondTheQueueAreRefusedAtOnce) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir), 64, [](ServeOptions& o) {
    o.http_threads = 2;
    o.http_queue = 2;
    o.request_seconds = 30.0;
  });
  std::vector<int> idle;
  for (int i = 0; i < 4; ++i) {  // two held by the threads, two waiting
    idle.push_back(::socket(AF_INET, SOCK_STREAM, 0));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(s.server->port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(idle.back(), reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string reply = web_raw_exchange(s.server->port(), "GET / HTTP/1.1\r\n", 5000);
  EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 503") << reply;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  for (const int fd : idle) ::close(fd);
  // Served again once the workers have seen the idle connections close (within a few seconds, far
  // inside the 30 s request deadline, which would otherwise free them).
  int status = 0;
  for (int attempt = 0; attempt < 50 && status != 200; ++attempt) {
    status = web_status(s.client().Get("/api/dataset"));
    if (status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(status, 200);
}

TEST(WebServer, DepthOfAnotherSizeThanTheCameraIsRefused) {
  TempDir dir;
  const std::string data = web_dataset_copy(dir);
  render::write_depth_png(data + "/depth/00000001.png", cv::Mat1f(2000, 3000, 0.5f));  // the camera is 320 x 240
  const WebRunning s(data);
  const auto r = s.client().Get("/api/frames/00000001/depth");
  EXPECT_EQ(web_status(r), 500);
  ASSERT_TRUE(r);
  EXPECT_LT(r->body.size(), 1000u);
  const std::string e = web_body(r)["error"];
  EXPECT_NE(e.find("depth/00000001.png"), std::string::npos) << e;
  EXPECT_NE(e.find("3000"), std::string::npos) << e;
  EXPECT_EQ(web_status(s.client().Get("/api/frames/00000000/depth")), 200);
}

TEST(WebServer, MalformedNumbersAndTextAre400WithOneLine) {
  TempDir dir;
  const WebRunning s(web_dataset_copy(dir));
  auto c = s.client();
  const std::string f = "/api/frames/00000000";
  for (const std::string& body : {std::string(R"({"version": 1e999, "clicks": []})"),
                                 std::string(R"({"version": 0, "clicks": [{"joint": "wrist", "u": -1e400, "v": 1, "visible": true}]})"),
                                 std::string("{\"version\": 0, \"clicks\": [], \"note\": \"\xff\xfe\"}"),
                                 std::string("{\"version\": 0, \"clicks\": [{\"joint\": \"wr\xc3\", \"u\": 1, \"v\": 1}]}")}) {
    const auto r = c.Put(f + "/clicks", body, "application/json");
    EXPECT_EQ(web_status(r), 400) << body;
    ASSERT_TRUE(r);
    const std::string e = web_body(r)["error"];
    EXPECT_EQ(e.find("json.exception"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    EXPECT_EQ(e.rfind("request body: ", 0), 0u) << e;
  }
  // A frame id that is not UTF-8 is quoted back readably.
  for (const char* path : {"/api/frames/%FF%FE", "/api/frames/%C3", "/api/nothing%FF"}) {
    const auto r = c.Get(path);
    EXPECT_EQ(web_status(r), 404) << path;
    ASSERT_TRUE(r);
    EXPECT_TRUE(json::parse(r->body)["error"].is_string()) << r->body;
  }
}

TEST(WebServeCli, BadInputIsOneLine) {
  using handforge::testing::expect_error;
  using handforge::testing::run_cli;
  TempDir dir;
  const std::string q = "'";
  expect_error(run_cli("annotate serve --data " + q + (dir / "nothing") + q + " --posedb " + web_fixture().posedb), "dataset.json");
  const std::string data = web_dataset_copy(dir);
  std::ofstream(dir / "bad.hfdb") << "not a pose database";
  expect_error(run_cli("annotate serve --data " + data + " --posedb " + (dir / "bad.hfdb")), "bad.hfdb");
  expect_error(run_cli("annotate serve --data " + data + " --posedb " + (dir / "missing.hfdb")), "missing.hfdb");
  expect_error(run_cli("annotate serve --data " + data + " --posedb " + web_fixture().posedb + " --port 70000"), "--port 70000");
  expect_error(run_cli("annotate serve --data " + data + " --posedb " + web_fixture().posedb + " --segment-model " + (dir / "no.model")),
               "--segment-model " + (dir / "no.model") + ": no such file");
  TempDir other;
  const WebRunning busy(web_dataset_copy(other));
  expect_error(run_cli("annotate serve --data " + data + " --posedb " + web_fixture().posedb + " --port " +
                       std::to_string(busy.server->port())),
               "in use");
}

}  // namespace
}  // namespace handforge::annotator::web
