#include "annotator/web/bounded_http_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace handforge::annotator::web {

namespace {

using Clock = std::chrono::steady_clock;

// Set while the pool runs a connection it has no room for: the server then refuses it at once.
thread_local bool refusing_connection = false;
// When the connection the pool runs was accepted: its first request's deadline counts from there,
// so that a connection which waited out the deadline in the queue (behind slow ones) is closed at
// once instead of taking a thread for another deadline.
thread_local Clock::time_point connection_accepted;

// httplib's ThreadPool with a bounded queue: a connection that finds `queue` others waiting is handed
// back at once, flagged, on the accepting thread (which only writes a 503 and closes it).
class BoundedPool : public httplib::TaskQueue {
 public:
  BoundedPool(int workers, int queue) : limit_(static_cast<size_t>(queue)) {
    for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
  }
  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      if (!stopping_ && tasks_.size() < limit_) {
        tasks_.push_back({std::move(fn), Clock::now()});
        ready_.notify_one();
        return;
      }
    }
    refusing_connection = true;
    connection_accepted = Clock::now();
    fn();
    refusing_connection = false;
  }
  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      Task task;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
        if (tasks_.empty()) return;  // stopping, and every accepted connection served
        task = std::move(tasks_.front());
        tasks_.pop_front();
      }
      connection_accepted = task.accepted;
      task.fn();
    }
  }

  struct Task {
    std::function<void()> fn;
    Clock::time_point accepted;
  };
  size_t limit_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Task> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

int millis_until(Clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return ms <= 0 ? 0 : static_cast<int>(std::min<long long>(ms, 1 << 30));
}

// Waits until `sock` can be read (POLLIN) or written (POLLOUT), at most until `deadline`; false
// once the deadline has passed, even if the socket is ready (a client trickling bytes is always
// ready).
bool wait_for(socket_t sock, short events, Clock::time_point deadline) {
  for (;;) {
    const int ms = millis_until(deadline);
    if (ms == 0) return false;
    pollfd p{sock, events, 0};
    const int n = ::poll(&p, 1, ms);
    if (n > 0) return true;
    if (n == 0 || errno != EINTR) return false;
  }
}

void address_of(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if ((peer ? ::getpeername(sock, reinterpret_cast<sockaddr*>(&addr), &len)
            : ::getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len)) != 0)
    return;
  char text[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &a->sin_addr, text, sizeof text);
    port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof text);
    port = ntohs(a->sin6_port);
  }
  ip = text;
}

// A client connection whose reads and writes all end at the current request's deadline.
class DeadlineStream : public httplib::Stream {
 public:
  explicit DeadlineStream(socket_t sock) : sock_(sock) {}
  void set_deadline(Clock::time_point t) { deadline_ = t; }
  bool has_buffered() const { return begin_ < end_; }

  bool is_readable() const override { return has_buffered() || wait_for(sock_, POLLIN, deadline_); }
  bool is_writable() const override { return wait_for(sock_, POLLOUT, deadline_); }
  ssize_t read(char* ptr, size_t size) override {
    if (!has_buffered()) {
      if (!wait_for(sock_, POLLIN, deadline_)) return -1;
      const ssize_t n = ::recv(sock_, buffer_, sizeof buffer_, 0);
      if (n <= 0) return n;
      begin_ = 0;
      end_ = static_cast<size_t>(n);
    }
    const size_t n = std::min(size, end_ - begin_);
    std::memcpy(ptr, buffer_ + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }
  // All of it or -1, never past the deadline: a blocking send of a large reply would wait as long
  // as the client does not read; this one sends what fits and waits again. (httplib writes the
  // status line and headers with one call, so a partial write would lose their end.)
  ssize_t write(const char* ptr, size_t size) override {
    for (size_t sent = 0; sent < size;) {
      if (!is_writable()) return -1;
      const ssize_t n = ::send(sock_, ptr + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) sent += static_cast<size_t>(n);
      else if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) return -1;
    }
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { address_of(sock_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address_of(sock_, false, ip, port); }
  socket_t socket() const override { return sock_; }

 private:
  socket_t sock_;
  Clock::time_point deadline_ = Clock::now();
  char buffer_[4096];
  size_t begin_ = 0, end_ = 0;
};

// Request bytes from memory, reply bytes into a string (respond()).
class MemoryStream : public httplib::Stream {
 public:
  explicit MemoryStream(std::string_view input) : input_(input) {}
  bool at_end() const { return input_.empty(); }
  const std::string& output() const { return output_; }

  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, input_.size());
    std::memcpy(ptr, input_.data(), n);
    input_.remove_prefix(n);
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    output_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { ip = "127.0.0.1", port = 40000; }
  void get_local_ip_and_port(std::string& ip, int& port) const override { ip = "127.0.0.1", port = 8080; }
  socket_t socket() const override { return INVALID_SOCKET; }

 private:
  std::string_view input_;
  std::string output_;
};

void close_connection(socket_t sock) {
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
}

// The whole reply to a connection there is no room for; written without waiting.
void refuse_busy(socket_t sock) {
  static constexpr std::string_view kBody = R"({"error": "the server is busy with other connections; retry"})";
  const std::string reply = "HTTP/1.1 503 Service Unavailable\r\nConnection: close\r\nContent-Type: application/json\r\n"
                            "Retry-After: 1\r\nContent-Length: " +
                            std::to_string(kBody.size()) + "\r\n\r\n" + std::string(kBody);
  [[maybe_unused]] const ssize_t sent = ::send(sock, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  close_connection(sock);
}

}  // namespace

BoundedHttpServer::BoundedHttpServer(const ConnectionLimits& limits) : limits_(limits) {
  new_task_queue = [limits] { return new BoundedPool(limits.workers, limits.queue); };
  // httplib announces these in each reply's Keep-Alive header; the connection loop below keeps them.
  set_keep_alive_max_count(static_cast<size_t>(limits.requests_per_connection));
  set_keep_alive_timeout(std::chrono::duration_cast<std::chrono::seconds>(limits.idle).count());
}

bool BoundedHttpServer::process_and_close_socket(socket_t sock) {
  if (refusing_connection) {
    refuse_busy(sock);
    return false;
  }
  DeadlineStream stream(sock);
  bool ok = true;
  for (int n = 0; n < limits_.requests_per_connection && svr_sock_ != INVALID_SOCKET; ++n) {
    // The first request's deadline runs from the connection's accept; a later one's from its first
    // byte, after an idle wait.
    if (n > 0) {
      stream.set_deadline(Clock::now() + limits_.idle);
      if (!stream.has_buffered() && !stream.is_readable()) break;
    }
    stream.set_deadline((n == 0 ? connection_accepted : Clock::now()) + limits_.request_deadline);
    bool closed = false;
    ok = process_request(stream, n + 1 == limits_.requests_per_connection, closed, nullptr);
    if (!ok || closed) break;
  }
  close_connection(sock);
  return ok;
}

std::string BoundedHttpServer::respond(std::string_view input) {
  MemoryStream stream(input);
  for (int n = 0; n < limits_.requests_per_connection && !stream.at_end(); ++n) {
    bool closed = false;
    if (!process_request(stream, false, closed, nullptr) || closed) break;
  }
  return stream.output();
}

}  // namespace handforge::annotator::web
