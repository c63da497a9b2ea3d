#include "dvpf/sim/demonstration.hpp"

#include <fstream>
#include <sstream>

#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {

void write_demonstration_csv(const Demonstration& demo, std::ostream& out) {
  out << io::kDemoCsvHeader << '\n';
  for (const auto& s : demo.samples) {
    const core::State4 state(s.p_W_m.x(), s.p_W_m.y(), s.p_W_m.z(), wrap_angle(s.yaw_rad));
    const core::Velocity4 command(s.command.v_W_mps.x(), s.command.v_W_mps.y(),
                                  s.command.v_W_mps.z(), s.command.yaw_rate_radps);
    io::write_demo_row(out, s.t_s, state, command);
  }
}

void save_demonstration_csv(const Demonstration& demo, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SimError("save_demonstration_csv: cannot open '" + path.string() + "'");
  write_demonstration_csv(demo, out);
  if (!out) throw SimError("save_demonstration_csv: failed writing '" + path.string() + "'");
}

std::vector<DemoSample> load_demonstration_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileFormatError(path.string() + ": cannot open demonstration CSV");
  std::string line;
  if (!std::getline(in, line) || line != io::kDemoCsvHeader) {
    throw FileFormatError(path.string() + ": line 1: expected header '" +
                          std::string(io::kDemoCsvHeader) + "'");
  }
  std::vector<DemoSample> out;
  for (int n = 2; std::getline(in, line); ++n) {
    DemoSample s;
    double v[9];
    std::istringstream ss(line);
    for (int i = 0; i < 9; ++i) {
      std::string cell;
      if (!std::getline(ss, cell, ',')) {
        throw FileFormatError(path.string() + ": line " + std::to_string(n) +
                              ": expected 9 columns");
      }
      try {
        v[i] = std::stod(cell);
      } catch (const std::exception&) {
        throw FileFormatError(path.string() + ": line " + std::to_string(n) + ": bad number '" +
                              cell + "'");
      }
    }
    s.t_s = v[0];
    s.p_W_m = Eigen::Vector3d(v[1], v[2], v[3]);
    s.yaw_rad = v[4];
    s.command.v_W_mps = Eigen::Vector3d(v[5], v[6], v[7]);
    s.command.yaw_rate_radps = v[8];
    out.push_back(s);
  }
  return out;
}

}  // namespace dvpf::sim
