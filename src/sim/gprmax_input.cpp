#include "gprmap/sim/gprmax_input.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/text.h"

namespace gprmap::sim {
namespace {

/// One `#command: arguments` line.
struct Command {
  std::string name;  ///< without '#' and ':'
  std::vector<std::string> args;
  int line = 0;
};

class Parser {
 public:
  explicit Parser(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(int line, const std::string& why) const {
    throw FormatError(fmt::format("{}:{}: {}", name_, line, why));
  }

  std::vector<Command> split(const std::string& text) const {
    std::vector<Command> cmds;
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    while (std::getline(in, raw)) {
      ++line;
      const auto first = raw.find_first_not_of(" \t\r");
      if (first == std::string::npos || raw[first] != '#') continue;  // comment or blank
      const std::string body = raw.substr(first + 1);
      const auto colon = body.find(':');
      if (colon == std::string::npos) {
        fail(line, fmt::format("command '#{}' has no ':' after its name", text::trim(body)));
      }
      Command c;
      c.name = text::trim(body.substr(0, colon));
      c.line = line;
      std::istringstream args(body.substr(colon + 1));
      for (std::string a; args >> a;) c.args.push_back(a);
      cmds.push_back(std::move(c));
    }
    return cmds;
  }

  double number(const Command& c, std::size_t i) const {
    const std::string& s = c.args[i];
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE || std::isnan(v)) {
      fail(c.line, fmt::format("#{}: argument {} ('{}') is not a number", c.name, i + 1, s));
    }
    if (!std::isfinite(v))
      fail(c.line, fmt::format("#{}: argument {} ('{}') is not a finite number", c.name, i + 1, s));
    return v;
  }

  Eigen::Vector3d vec3(const Command& c, std::size_t first) const {
    return {number(c, first), number(c, first + 1), number(c, first + 2)};
  }

  void argCount(const Command& c, std::size_t min, std::size_t max) const {
    if (c.args.size() < min || c.args.size() > max) {
      const std::string expected =
          min == max ? std::to_string(min) : fmt::format("{} to {}", min, max);
      fail(c.line, fmt::format("#{} takes {} arguments, got {}", c.name, expected, c.args.size()));
    }
  }

  bool flag(const Command& c, std::size_t i) const {
    const std::string& s = c.args[i];
    if (s == "y") return true;
    if (s == "n") return false;
    fail(c.line,
         fmt::format("#{}: dielectric smoothing flag must be 'y' or 'n', got '{}'", c.name, s));
  }

  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

bool isBuiltinMaterial(const std::string& name) { return name == "pec" || name == "free_space"; }

bool isIntegerLiteral(const std::string& s) {
  if (s.empty()) return false;
  std::size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  return true;
}

}  // namespace

ModelSpec parseGprMaxInputText(const std::string& text, const std::string& name) {
  Parser p(name);
  ModelSpec m;
  m.source_path = name;
  std::set<std::string> seen_single;
  std::set<std::string> material_names;
  std::set<std::string> waveform_ids;
  std::vector<std::pair<const Command*, std::string>> waveform_refs;

  const std::vector<Command> cmds = p.split(text);
  for (const Command& c : cmds) {
    const std::string& n = c.name;
    const bool single = n == "title" || n == "domain" || n == "dx_dy_dz" || n == "time_window" ||
                        n == "src_steps" || n == "rx_steps" || n == "pml_cells";
    if (single && !seen_single.insert(n).second) {
      p.fail(c.line, fmt::format("#{} given more than once", n));
    }
    if (n == "title") {
      std::string t;
      for (const auto& a : c.args) t += (t.empty() ? "" : " ") + a;
      m.title = t;
    } else if (n == "domain" || n == "dx_dy_dz") {
      p.argCount(c, 3, 3);
      const Eigen::Vector3d v = p.vec3(c, 0);
      if ((v.array() <= 0.0).any()) {
        p.fail(c.line, fmt::format("#{}: sizes must be > 0, got {} {} {}", n, v.x(), v.y(), v.z()));
      }
      (n == "domain" ? m.domain_m : m.spacing_m) = v;
    } else if (n == "time_window") {
      p.argCount(c, 1, 1);
      if (isIntegerLiteral(c.args[0])) {
        const long it = std::strtol(c.args[0].c_str(), nullptr, 10);
        if (it < 2) p.fail(c.line, fmt::format("#time_window: {} iterations is too few", it));
        m.time_window_iterations = it;
      } else {
        const double tw = p.number(c, 0);
        if (!(tw > 0.0)) p.fail(c.line, fmt::format("#time_window must be > 0, got {}", tw));
        m.time_window_s = tw;
      }
    } else if (n == "material") {
      p.argCount(c, 5, 5);
      MaterialSpec mat{c.args[4],      p.number(c, 0), p.number(c, 1),
                       p.number(c, 2), p.number(c, 3), true};
      if (isBuiltinMaterial(mat.name)) {
        p.fail(c.line, fmt::format("#material: '{}' is a built-in material and cannot be redefined",
                                   mat.name));
      }
      if (!material_names.insert(mat.name).second) {
        p.fail(c.line, fmt::format("#material: '{}' is defined twice", mat.name));
      }
      if (!(mat.eps_r >= 1.0))
        p.fail(c.line,
               fmt::format("#material: relative permittivity must be >= 1, got {}", mat.eps_r));
      if (!(mat.sigma_S_per_m >= 0.0))
        p.fail(c.line,
               fmt::format("#material: conductivity must be >= 0, got {}", mat.sigma_S_per_m));
      if (!(mat.mu_r >= 1.0))
        p.fail(c.line,
               fmt::format("#material: relative permeability must be >= 1, got {}", mat.mu_r));
      if (!(mat.sigma_m_ohm_per_m >= 0.0))
        p.fail(c.line,
               fmt::format("#material: magnetic loss must be >= 0, got {}", mat.sigma_m_ohm_per_m));
      if (std::isinf(mat.sigma_S_per_m)) mat.averagable = false;
      m.materials.push_back(mat);
    } else if (n == "waveform") {
      p.argCount(c, 4, 4);
      Waveform w;
      try {
        w.type = parseWaveformType(c.args[0]);
      } catch (const ConfigError& e) {
        p.fail(c.line, e.what());
      }
      w.amplitude = p.number(c, 1);
      w.frequency_hz = p.number(c, 2);
      w.id = c.args[3];
      if (!(w.frequency_hz > 0.0 && w.frequency_hz <= 1e12))
        p.fail(c.line,
               fmt::format("#waveform: frequency must be > 0 and at most 1 THz, got {:g} Hz",
                           w.frequency_hz));
      if (!waveform_ids.insert(w.id).second)
        p.fail(c.line, fmt::format("#waveform: '{}' is defined twice", w.id));
      m.waveforms.push_back(w);
    } else if (n == "hertzian_dipole") {
      p.argCount(c, 5, 7);
      if (c.args[0] != "z") {
        p.fail(c.line, fmt::format("#hertzian_dipole: polarisation '{}' is not supported; a 2D TMz "
                                   "model has only z-polarised sources",
                                   c.args[0]));
      }
      SourceSpec s;
      s.position_m = p.vec3(c, 1);
      s.waveform_id = c.args[4];
      s.line = c.line;
      if (c.args.size() >= 6) s.start_s = p.number(c, 5);
      if (c.args.size() == 6)
        p.fail(c.line, "#hertzian_dipole: a start time needs a stop time too");
      if (c.args.size() == 7) {
        s.stop_s = p.number(c, 6);
        if (s.start_s < 0.0 || *s.stop_s <= s.start_s) {
          p.fail(c.line, fmt::format("#hertzian_dipole: need 0 <= start < stop, got {} and {}",
                                     s.start_s, *s.stop_s));
        }
      }
      waveform_refs.emplace_back(&c, s.waveform_id);
      m.sources.push_back(s);
    } else if (n == "rx") {
      if (c.args.size() != 3 && c.args.size() < 5) {
        p.fail(c.line, fmt::format("#rx takes 3 arguments, or 3 plus an id and outputs, got {}",
                                   c.args.size()));
      }
      ReceiverSpec r;
      r.position_m = p.vec3(c, 0);
      r.line = c.line;
      if (c.args.size() > 3) {
        r.id = c.args[3];
        for (std::size_t i = 4; i < c.args.size(); ++i) {
          const std::string& o = c.args[i];
          if (o != "Ex" && o != "Ey" && o != "Ez" && o != "Hx" && o != "Hy" && o != "Hz") {
            p.fail(c.line,
                   fmt::format("#rx: output '{}' is not a field component (Ex Ey Ez Hx Hy Hz)", o));
          }
          r.outputs.push_back(o);
        }
      }
      m.receivers.push_back(r);
    } else if (n == "src_steps" || n == "rx_steps") {
      p.argCount(c, 3, 3);
      (n == "src_steps" ? m.src_steps_m : m.rx_steps_m) = p.vec3(c, 0);
    } else if (n == "box" || n == "cylinder") {
      const bool box = n == "box";
      const std::size_t base = box ? 7 : 8;
      p.argCount(c, base, base + 1);
      GeometrySpec g;
      g.kind = box ? GeometrySpec::Kind::kBox : GeometrySpec::Kind::kCylinder;
      g.p1_m = p.vec3(c, 0);
      g.p2_m = p.vec3(c, 3);
      if (!box) g.radius_m = p.number(c, 6);
      g.material = c.args[base - 1];
      if (c.args.size() == base + 1) g.averaging = p.flag(c, base);
      g.line = c.line;
      if (box && ((g.p2_m - g.p1_m).array() <= 0.0).any()) {
        p.fail(c.line, "#box: the upper corner must be above the lower corner in x, y and z");
      }
      if (!box && !(g.radius_m > 0.0)) {
        p.fail(c.line, fmt::format("#cylinder: radius must be > 0, got {}", g.radius_m));
      }
      if ((g.p1_m.array() < 0.0).any() || (g.p2_m.array() < 0.0).any()) {
        p.fail(c.line, fmt::format("#{}: coordinates must not be negative", n));
      }
      m.geometry.push_back(g);
    } else if (n == "pml_cells") {
      if (c.args.size() != 1 && c.args.size() != 6) {
        p.fail(c.line, fmt::format("#pml_cells takes 1 or 6 arguments, got {}", c.args.size()));
      }
      for (std::size_t i = 0; i < 6; ++i) {
        const std::string& s = c.args[c.args.size() == 1 ? 0 : i];
        if (!isIntegerLiteral(s) || std::strtol(s.c_str(), nullptr, 10) < 0) {
          p.fail(c.line, fmt::format("#pml_cells: '{}' is not a non-negative whole number", s));
        }
        m.pml_cells[i] = static_cast<int>(std::strtol(s.c_str(), nullptr, 10));
      }
    } else {
      p.fail(c.line, fmt::format("#{} is not supported by gprmap's 2D TMz engine", n));
    }
  }

  const int last_line = cmds.empty() ? 1 : cmds.back().line;
  for (const char* required : {"domain", "dx_dy_dz", "time_window"}) {
    if (!seen_single.count(required)) {
      p.fail(last_line, fmt::format("required command #{} is missing", required));
    }
  }
  for (const auto& [cmd, id] : waveform_refs) {
    if (!waveform_ids.count(id)) {
      p.fail(cmd->line, fmt::format("#{}: waveform '{}' was never defined", cmd->name, id));
    }
  }
  for (const GeometrySpec& g : m.geometry) {
    if (!isBuiltinMaterial(g.material) && !material_names.count(g.material)) {
      p.fail(g.line,
             fmt::format("#{}: material '{}' was never defined",
                         g.kind == GeometrySpec::Kind::kBox ? "box" : "cylinder", g.material));
    }
  }
  if (m.sources.empty()) p.fail(last_line, "the model has no source (#hertzian_dipole)");
  if (m.receivers.empty()) p.fail(last_line, "the model has no receiver (#rx)");
  return m;
}

ModelSpec parseGprMaxInput(const std::filesystem::path& path) {
  return parseGprMaxInputText(readWholeFile(path), path.string());
}

}  // namespace gprmap::sim
