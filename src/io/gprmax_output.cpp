#include "gprmap/io/gprmax_output.h"

#include <fmt/format.h>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmax_read.h"
#include "hdf5_handle.h"

namespace gprmap::io {
namespace fs = std::filesystem;
using detail::H5Id;

namespace {

// ----- reading -----------------------------------------------------------------------------------

class Reader {
 public:
  explicit Reader(const fs::path& path) : path_(path.string()) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(fmt::format("{}: not a gprMax output file: {}", path_, what));
  }

  bool hasAttr(hid_t obj, const char* name) const { return H5Aexists(obj, name) > 0; }

  H5Id openAttr(hid_t obj, const char* name) const {
    H5Id a(H5Aopen(obj, name, H5P_DEFAULT));
    if (!a.valid()) fail(fmt::format("attribute '{}' missing", name));
    return a;
  }

  std::size_t attrElements(hid_t attr) const {
    H5Id space(H5Aget_space(attr));
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    return n < 0 ? 0 : static_cast<std::size_t>(n);
  }

  std::string string(hid_t obj, const char* name) const {
    H5Id a = openAttr(obj, name);
    H5Id type(H5Aget_type(a.get()));
    if (H5Tget_class(type.get()) != H5T_STRING) fail(fmt::format("'{}' is not a string", name));
    if (H5Tis_variable_str(type.get()) > 0) {
      H5Id mem(H5Tcopy(H5T_C_S1));
      H5Tset_size(mem.get(), H5T_VARIABLE);
      H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
      char* value = nullptr;
      if (H5Aread(a.get(), mem.get(), &value) < 0) fail(fmt::format("cannot read '{}'", name));
      std::string out = value ? value : "";
      H5free_memory(value);
      return out;
    }
    const std::size_t size = H5Tget_size(type.get());
    std::string out(size, '\0');
    H5Id mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), size);
    if (H5Aread(a.get(), mem.get(), out.data()) < 0) fail(fmt::format("cannot read '{}'", name));
    out.resize(std::strlen(out.c_str()));
    return out;
  }

  template <typename T>
  std::vector<T> numbers(hid_t obj, const char* name, std::size_t expected) const {
    H5Id a = openAttr(obj, name);
    const std::size_t n = attrElements(a.get());
    if (expected != 0 && n != expected) {
      fail(fmt::format("attribute '{}' has {} values, expected {}", name, n, expected));
    }
    std::vector<T> out(n);
    const hid_t mem = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    if (H5Aread(a.get(), mem, out.data()) < 0) fail(fmt::format("cannot read '{}'", name));
    return out;
  }

  /// Reads a float dataset of rank 1 or 2 as row-major values; returns its dimensions.
  std::vector<float> dataset(hid_t group, const std::string& name,
                             std::vector<hsize_t>& dims) const {
    H5Id d(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
    if (!d.valid()) fail(fmt::format("cannot open dataset '{}'", name));
    H5Id space(H5Dget_space(d.get()));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) fail(fmt::format("dataset '{}' has rank {}", name, rank));
    dims.assign(static_cast<std::size_t>(rank), 0);
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    // A damaged header can state dimensions of terabytes: no B-scan holds 2^31 values (8 GiB).
    constexpr double kMaxValues = 2147483648.0;
    double values = 1.0;
    for (hsize_t v : dims) values *= static_cast<double>(v);
    if (values > kMaxValues)
      fail(fmt::format("dataset '{}' states {} values, more than any B-scan holds", name, values));
    const std::size_t n = static_cast<std::size_t>(values);
    std::vector<float> out(n);
    if (n > 0 &&
        H5Dread(d.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
      fail(fmt::format("cannot read dataset '{}'", name));
    }
    return out;
  }

  /// `Position` of a receiver or source: an attribute since gprMax 3.0, a dataset in the 3.0 betas.
  std::optional<Eigen::Vector3d> position(hid_t group) const {
    if (hasAttr(group, "Position")) {
      const auto v = numbers<double>(group, "Position", 3);
      return Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (H5Lexists(group, "Position", H5P_DEFAULT) <= 0) return std::nullopt;
    H5Id d(H5Dopen2(group, "Position", H5P_DEFAULT));
    H5Id space(H5Dget_space(d.get()));
    if (H5Sget_simple_extent_npoints(space.get()) != 3) fail("'Position' must hold 3 values");
    double v[3];
    if (H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0) {
      fail("cannot read 'Position'");
    }
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  std::vector<Eigen::Vector3d> positions(hid_t group) const {
    std::vector<Eigen::Vector3d> out;
    if (H5Lexists(group, "Positions", H5P_DEFAULT) <= 0) return out;
    std::vector<hsize_t> dims;
    std::vector<float> unused;
    H5Id d(H5Dopen2(group, "Positions", H5P_DEFAULT));
    H5Id space(H5Dget_space(d.get()));
    dims.assign(2, 0);
    if (H5Sget_simple_extent_ndims(space.get()) != 2) fail("'Positions' must be (traces, 3)");
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    if (dims[1] != 3) fail("'Positions' must be (traces, 3)");
    std::vector<double> values(dims[0] * 3);
    if (H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
      fail("cannot read 'Positions'");
    }
    for (std::size_t i = 0; i < dims[0]; ++i) {
      out.emplace_back(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
    }
    return out;
  }

 private:
  std::string path_;
};

std::vector<std::string> datasetNames(hid_t group) {
  std::vector<std::string> names;
  H5G_info_t info{};
  if (H5Gget_info(group, &info) < 0) return names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len <= 0) continue;
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    H5O_info_t obj{};
    if (H5Oget_info_by_name(group, name.c_str(), &obj, H5P_DEFAULT) >= 0 &&
        obj.type == H5O_TYPE_DATASET && name != "Positions" && name != "Position") {
      names.push_back(name);
    }
  }
  return names;
}

// ----- writing -----------------------------------------------------------------------------------

class Writer {
 public:
  Writer(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}

  void check(herr_t rc, const std::string& what) const {
    if (rc < 0) throw IoError(fmt::format("{}: HDF5 write of {} failed", path_, what));
  }

  void string(hid_t obj, const char* name, const std::string& value) const {
    H5Id type(H5Tcopy(H5T_C_S1));
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    H5Id space(H5Screate(H5S_SCALAR));
    H5Id a(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    const char* c = value.c_str();
    check(a.valid() ? H5Awrite(a.get(), type.get(), &c) : -1, name);
  }

  template <typename T>
  void numbers(hid_t obj, const char* name, const T* values, std::size_t n, bool scalar) const {
    const hsize_t dims[1] = {n};
    H5Id space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr));
    const hid_t file_type = std::is_same_v<T, double> ? H5T_IEEE_F64LE : H5T_STD_I64LE;
    const hid_t mem_type = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    H5Id a(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
    check(a.valid() ? H5Awrite(a.get(), mem_type, values) : -1, name);
  }

  void dataset(hid_t group, const std::string& name, const std::vector<hsize_t>& dims,
               hid_t file_type, hid_t mem_type, const void* data) const {
    H5Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    H5Id d(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                      H5P_DEFAULT));
    check(d.valid() ? H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : -1, name);
  }

  H5Id group(hid_t parent, const std::string& name) const {
    H5Id g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!g.valid()) throw IoError(fmt::format("{}: cannot create group {}", path_, name));
    return g;
  }

  void positions(hid_t group, const std::vector<Eigen::Vector3d>& positions) const {
    if (positions.empty()) return;
    std::vector<double> values;
    for (const auto& p : positions) values.insert(values.end(), {p.x(), p.y(), p.z()});
    dataset(group, "Positions", {positions.size(), 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
            values.data());
  }

  hid_t file() const { return file_; }

 private:
  hid_t file_;
  std::string path_;
};

void checkConsistent(const GprMaxOutput& out, const std::string& path) {
  if (out.iterations <= 0 || out.traces <= 0) {
    throw ConfigError(fmt::format("{}: iterations and traces must be > 0", path));
  }
  if (!out.merged && out.traces != 1) {
    throw ConfigError(
        fmt::format("{}: a single-run file holds one trace, got {}", path, out.traces));
  }
  const auto expected = static_cast<std::size_t>(out.iterations * out.traces);
  for (const auto& rx : out.rxs) {
    for (const auto& [name, values] : rx.components) {
      if (values.size() != expected) {
        throw ConfigError(fmt::format("{}: {} component {} holds {} values, expected {}", path,
                                      rx.name, name, values.size(), expected));
      }
    }
  }
}

}  // namespace

GprMaxOutput detail::readGprMaxInProcess(const fs::path& path) {
  const std::string p = path.string();
  detail::QuietHdf5Errors quiet;
  H5Id file(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw IoError(fmt::format("{}: cannot open HDF5 file", p));
  Reader r(path);
  const hid_t root = file.get();

  GprMaxOutput out;
  out.gprmax_version = r.hasAttr(root, "gprMax") ? r.string(root, "gprMax") : "";
  out.writer = r.hasAttr(root, "Writer") ? r.string(root, "Writer") : "";
  out.title = r.hasAttr(root, "Title") ? r.string(root, "Title") : "";
  out.iterations = r.numbers<std::int64_t>(root, "Iterations", 1)[0];
  out.dt_s = r.numbers<double>(root, "dt", 1)[0];
  if (out.iterations <= 0) r.fail(fmt::format("Iterations is {}", out.iterations));
  // A GPR time step lies between femtoseconds and microseconds; inf or 1e300 s is a damaged file.
  if (!(out.dt_s > 0 && out.dt_s < 1e-3)) r.fail(fmt::format("dt is {} s", out.dt_s));
  if (r.hasAttr(root, "PulseDeparture")) {
    out.pulse_departure_s = r.numbers<double>(root, "PulseDeparture", 1)[0];
    const double window_s = static_cast<double>(out.iterations) * out.dt_s;
    if (!(*out.pulse_departure_s >= 0 && *out.pulse_departure_s < window_s))
      r.fail(fmt::format("PulseDeparture is {} s, outside the time window (0 to {} s)",
                         *out.pulse_departure_s, window_s));
  }
  // gprMax 3.0 named these 'dx, dy, dz' and 'nx, ny, nz'.
  for (const char* name : {"dx_dy_dz", "dx, dy, dz"}) {
    if (!out.dx_dy_dz_m && r.hasAttr(root, name)) {
      auto v = r.numbers<double>(root, name, 3);
      out.dx_dy_dz_m = std::array<double, 3>{v[0], v[1], v[2]};
    }
  }
  for (const char* name : {"nx_ny_nz", "nx, ny, nz"}) {
    if (!out.nx_ny_nz && r.hasAttr(root, name)) {
      auto v = r.numbers<std::int64_t>(root, name, 3);
      out.nx_ny_nz = std::array<std::int64_t, 3>{v[0], v[1], v[2]};
    }
  }
  for (auto [name, target] : {std::pair{"srcsteps", &out.srcsteps},
                              {"txsteps", &out.srcsteps},
                              {"rxsteps", &out.rxsteps}}) {
    if (r.hasAttr(root, name)) {
      auto v = r.numbers<std::int64_t>(root, name, 3);
      *target = {v[0], v[1], v[2]};
    }
  }
  const std::int64_t nrx = r.numbers<std::int64_t>(root, "nrx", 1)[0];
  if (nrx < 0) r.fail(fmt::format("nrx is {}", nrx));

  bool first_dataset = true;
  for (std::int64_t i = 1; i <= nrx; ++i) {
    const std::string gname = fmt::format("/rxs/rx{}", i);
    if (H5Lexists(root, "rxs", H5P_DEFAULT) <= 0 ||
        H5Lexists(root, gname.c_str(), H5P_DEFAULT) <= 0) {
      r.fail(fmt::format("group {} missing", gname));
    }
    H5Id g(H5Gopen2(root, gname.c_str(), H5P_DEFAULT));
    GprMaxReceiver rx;
    rx.name = r.hasAttr(g.get(), "Name") ? r.string(g.get(), "Name") : fmt::format("rx{}", i);
    if (const auto p = r.position(g.get())) rx.position_m = *p;
    rx.positions_m = r.positions(g.get());
    for (const std::string& name : datasetNames(g.get())) {
      std::vector<hsize_t> dims;
      std::vector<float> values = r.dataset(g.get(), name, dims);
      const bool merged = dims.size() == 2;
      const std::int64_t traces = merged ? static_cast<std::int64_t>(dims[1]) : 1;
      if (static_cast<std::int64_t>(dims[0]) != out.iterations) {
        r.fail(fmt::format("{}/{} has {} rows but Iterations is {}", gname, name, dims[0],
                           out.iterations));
      }
      if (first_dataset) {
        out.merged = merged;
        out.traces = traces;
        first_dataset = false;
      } else if (merged != out.merged || traces != out.traces) {
        r.fail(fmt::format("{}/{} has a different shape from the other datasets", gname, name));
      }
      rx.components.emplace(name, std::move(values));
    }
    if (!rx.positions_m.empty() && static_cast<std::int64_t>(rx.positions_m.size()) != out.traces) {
      r.fail(fmt::format("{}/Positions has {} rows for {} traces", gname, rx.positions_m.size(),
                         out.traces));
    }
    out.rxs.push_back(std::move(rx));
  }
  // Sources: /srcs/srcN, or /txs/txN in the gprMax 3.0 betas.
  const bool old_txs =
      H5Lexists(root, "srcs", H5P_DEFAULT) <= 0 && H5Lexists(root, "txs", H5P_DEFAULT) > 0;
  if (H5Lexists(root, "srcs", H5P_DEFAULT) > 0 || old_txs) {
    for (std::int64_t i = 1;; ++i) {
      const std::string gname =
          old_txs ? fmt::format("/txs/tx{}", i) : fmt::format("/srcs/src{}", i);
      if (H5Lexists(root, gname.c_str(), H5P_DEFAULT) <= 0) break;
      H5Id g(H5Gopen2(root, gname.c_str(), H5P_DEFAULT));
      GprMaxSource src;
      src.type = r.hasAttr(g.get(), "Type") ? r.string(g.get(), "Type") : "";
      if (const auto p = r.position(g.get())) src.position_m = *p;
      src.positions_m = r.positions(g.get());
      out.srcs.push_back(std::move(src));
    }
  }
  return out;
}

void writeGprMaxOutput(const GprMaxOutput& out, const fs::path& path) {
  const std::string p = path.string();
  checkConsistent(out, p);
  detail::QuietHdf5Errors quiet;
  AtomicFile atomic(path);
  {
    H5Id file(H5Fcreate(atomic.tempPath().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!file.valid()) throw IoError(fmt::format("{}: cannot create HDF5 file", p));
    Writer w(file.get(), p);
    const hid_t root = file.get();
    const auto nrx = static_cast<std::int64_t>(out.rxs.size());
    const auto nsrc = static_cast<std::int64_t>(out.srcs.size());
    w.string(root, "gprMax", out.gprmax_version);
    if (!out.writer.empty()) w.string(root, "Writer", out.writer);
    w.string(root, "Title", out.title);
    w.numbers(root, "Iterations", &out.iterations, 1, true);
    w.numbers(root, "dt", &out.dt_s, 1, true);
    if (out.pulse_departure_s) w.numbers(root, "PulseDeparture", &*out.pulse_departure_s, 1, true);
    if (out.dx_dy_dz_m) w.numbers(root, "dx_dy_dz", out.dx_dy_dz_m->data(), 3, false);
    if (out.nx_ny_nz) w.numbers(root, "nx_ny_nz", out.nx_ny_nz->data(), 3, false);
    w.numbers(root, "nrx", &nrx, 1, true);
    w.numbers(root, "nsrc", &nsrc, 1, true);
    w.numbers(root, "srcsteps", out.srcsteps.data(), 3, false);
    w.numbers(root, "rxsteps", out.rxsteps.data(), 3, false);

    H5Id srcs = w.group(root, "srcs");
    for (std::size_t i = 0; i < out.srcs.size(); ++i) {
      H5Id g = w.group(srcs.get(), fmt::format("src{}", i + 1));
      w.string(g.get(), "Type", out.srcs[i].type);
      w.numbers(g.get(), "Position", out.srcs[i].position_m.data(), 3, false);
      w.positions(g.get(), out.srcs[i].positions_m);
    }
    H5Id rxs = w.group(root, "rxs");
    std::vector<hsize_t> dims{static_cast<hsize_t>(out.iterations)};
    if (out.merged) dims.push_back(static_cast<hsize_t>(out.traces));
    for (std::size_t i = 0; i < out.rxs.size(); ++i) {
      const GprMaxReceiver& rx = out.rxs[i];
      H5Id g = w.group(rxs.get(), fmt::format("rx{}", i + 1));
      w.string(g.get(), "Name", rx.name);
      w.numbers(g.get(), "Position", rx.position_m.data(), 3, false);
      w.positions(g.get(), rx.positions_m);
      for (const auto& [name, values] : rx.components) {
        w.dataset(g.get(), name, dims, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, values.data());
      }
    }
    if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) throw IoError(fmt::format("{}: flush failed", p));
  }
  atomic.commit();
}

GprMaxOutput readGprMaxOutput(const fs::path& path) {
  const std::string p = path.string();
  if (!fs::exists(path)) throw IoError(fmt::format("{}: no such file", p));
  {
    detail::QuietHdf5Errors quiet;
    if (H5Fis_hdf5(p.c_str()) <= 0) throw FormatError(fmt::format("{}: not an HDF5 file", p));
  }
  return detail::readGprMaxInChildProcess(path);
}

Radargram toRadargram(const GprMaxOutput& out, const std::string& source_path,
                      const std::string& component, std::size_t receiver) {
  if (receiver >= out.rxs.size()) {
    throw FormatError(fmt::format("{}: has {} receivers, rx{} requested", source_path,
                                  out.rxs.size(), receiver + 1));
  }
  const GprMaxReceiver& rx = out.rxs[receiver];
  auto it = rx.components.find(component);
  if (it == rx.components.end()) {
    throw FormatError(
        fmt::format("{}: receiver {} has no component {}", source_path, rx.name, component));
  }
  const auto samples = static_cast<std::size_t>(out.iterations);
  const auto traces = static_cast<std::size_t>(out.traces);
  Radargram rg(samples, traces, out.dt_s);
  for (std::size_t s = 0; s < samples; ++s) {
    for (std::size_t t = 0; t < traces; ++t) rg.at(s, t) = it->second[s * traces + t];
  }
  const GprMaxSource* src = out.srcs.empty() ? nullptr : &out.srcs.front();
  if (!rx.positions_m.empty() && src && src->positions_m.size() == rx.positions_m.size()) {
    for (std::size_t t = 0; t < traces; ++t) {
      rg.positions().push_back({src->positions_m[t], rx.positions_m[t]});
    }
  } else if (traces == 1 && src) {
    rg.positions().push_back({src->position_m, rx.position_m});
  }
  if (src) {
    rg.antenna().name = src->type;
    rg.antenna().separation_m = (rx.position_m - src->position_m).norm();
  }
  rg.antenna().pulse_departure_s = out.pulse_departure_s;
  const std::string software = out.writer.empty() ? "gprMax " + out.gprmax_version : out.writer;
  rg.provenance() = {source_path, "gprMax HDF5", software, out.title};
  return rg;
}

}  // namespace gprmap::io
