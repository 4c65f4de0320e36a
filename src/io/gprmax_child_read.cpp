// The child-process read: libhdf5 1.10 can crash, or loop forever, on corrupted files (found by
// fuzzing), so the library runs in a forked child with a deadline and hands the content back
// through a pipe.
#include <fmt/format.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>

#include "gprmap/core/error.h"
#include "gprmax_read.h"

namespace gprmap::io::detail {
namespace fs = std::filesystem;

namespace {

class Sink {
 public:
  template <typename T>
  void put(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf.append(s);
  }
  void put(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) put<double>(v[k]);
  }
  void put(const std::vector<Eigen::Vector3d>& v) {
    put<std::uint64_t>(v.size());
    for (const auto& x : v) put(x);
  }
  std::string buf;
};

class Source {
 public:
  Source(const std::string& b, const std::string& name) : b_(b), name_(name) {}
  template <typename T>
  T get() {
    if (pos_ + sizeof(T) > b_.size())
      throw FormatError(fmt::format("{}: incomplete result from the reader process", name_));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string string() {
    const auto n = get<std::uint64_t>();
    if (pos_ + n > b_.size())
      throw FormatError(fmt::format("{}: incomplete result from the reader process", name_));
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Eigen::Vector3d vec() {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = get<double>();
    return v;
  }
  std::vector<Eigen::Vector3d> vecs() {
    std::vector<Eigen::Vector3d> v(get<std::uint64_t>());
    for (auto& x : v) x = vec();
    return v;
  }

 private:
  const std::string& b_;
  std::string name_;
  std::size_t pos_ = 0;
};

void serialize(const GprMaxOutput& o, Sink& s) {
  s.put(o.gprmax_version);
  s.put(o.writer);
  s.put(o.title);
  s.put(o.iterations);
  s.put(o.traces);
  s.put(o.merged);
  s.put(o.dt_s);
  s.put(o.pulse_departure_s.has_value());
  if (o.pulse_departure_s) s.put(*o.pulse_departure_s);
  s.put(o.dx_dy_dz_m.has_value());
  if (o.dx_dy_dz_m) s.put(*o.dx_dy_dz_m);
  s.put(o.nx_ny_nz.has_value());
  if (o.nx_ny_nz) s.put(*o.nx_ny_nz);
  s.put(o.srcsteps);
  s.put(o.rxsteps);
  s.put<std::uint64_t>(o.srcs.size());
  for (const auto& src : o.srcs) {
    s.put(src.type);
    s.put(src.position_m);
    s.put(src.positions_m);
  }
  s.put<std::uint64_t>(o.rxs.size());
  for (const auto& rx : o.rxs) {
    s.put(rx.name);
    s.put(rx.position_m);
    s.put(rx.positions_m);
    s.put<std::uint64_t>(rx.components.size());
    for (const auto& [name, values] : rx.components) {
      s.put(name);
      s.put<std::uint64_t>(values.size());
      s.buf.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    }
  }
}

GprMaxOutput deserialize(Source& s) {
  GprMaxOutput o;
  o.gprmax_version = s.string();
  o.writer = s.string();
  o.title = s.string();
  o.iterations = s.get<std::int64_t>();
  o.traces = s.get<std::int64_t>();
  o.merged = s.get<bool>();
  o.dt_s = s.get<double>();
  if (s.get<bool>()) o.pulse_departure_s = s.get<double>();
  if (s.get<bool>()) o.dx_dy_dz_m = s.get<std::array<double, 3>>();
  if (s.get<bool>()) o.nx_ny_nz = s.get<std::array<std::int64_t, 3>>();
  o.srcsteps = s.get<std::array<std::int64_t, 3>>();
  o.rxsteps = s.get<std::array<std::int64_t, 3>>();
  o.srcs.resize(s.get<std::uint64_t>());
  for (auto& src : o.srcs) {
    src.type = s.string();
    src.position_m = s.vec();
    src.positions_m = s.vecs();
  }
  o.rxs.resize(s.get<std::uint64_t>());
  for (auto& rx : o.rxs) {
    rx.name = s.string();
    rx.position_m = s.vec();
    rx.positions_m = s.vecs();
    const auto n = s.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::string name = s.string();
      std::vector<float> values(s.get<std::uint64_t>());
      for (float& v : values) v = s.get<float>();
      rx.components.emplace(name, std::move(values));
    }
  }
  return o;
}

bool writeAll(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

GprMaxOutput readGprMaxInChildProcess(const fs::path& path) {
  const std::string p = path.string();
  int fds[2];
  if (::pipe(fds) != 0)
    throw IoError(fmt::format("{}: cannot create a pipe: {}", p, std::strerror(errno)));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw IoError(fmt::format("{}: cannot start the reader process: {}", p, std::strerror(errno)));
  }
  if (pid == 0) {  // child: read, send back, leave without running the parent's destructors
    ::close(fds[0]);
    Sink sink;
    char status = 0;
    try {
      const GprMaxOutput out = readGprMaxInProcess(path);
      serialize(out, sink);
    } catch (const IoError& e) {
      status = 1;
      sink.buf = e.what();
    } catch (const std::exception& e) {
      status = 2;
      sink.buf = e.what();
    }
    const bool ok = writeAll(fds[1], std::string(1, status) + sink.buf);
    ::close(fds[1]);
    ::_exit(ok ? 0 : 3);
  }
  ::close(fds[1]);
  // libhdf5 can also loop forever on a corrupted file: the child gets a deadline that no sound
  // file comes near (10 s plus 1 s per 10 MB).
  const auto limit =
      std::chrono::milliseconds(10000 + static_cast<long>(fs::file_size(path) / 10000));
  const auto deadline = std::chrono::steady_clock::now() + limit;
  std::string data;
  char chunk[1 << 16];
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd pfd{fds[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(std::max<long>(0, left.count())));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    throw FormatError(
        fmt::format("{}: corrupted HDF5 file: the HDF5 library did not finish reading it in {} s",
                    p, limit.count() / 1000));
  }
  if (WIFSIGNALED(wstatus)) {
    throw FormatError(
        fmt::format("{}: corrupted HDF5 file: the HDF5 library crashed reading it (signal {})", p,
                    WTERMSIG(wstatus)));
  }
  if (data.empty() || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
    throw FormatError(fmt::format("{}: corrupted HDF5 file: the reader process failed", p));
  }
  if (data[0] == 1) throw IoError(data.substr(1));
  if (data[0] == 2) throw FormatError(data.substr(1));
  const std::string payload = data.substr(1);
  Source source(payload, p);
  return deserialize(source);
}

}  // namespace gprmap::io::detail
