#include "dvpf/learner/transition_job.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/io/json_writer.hpp"

namespace dvpf::learner {

TransitionJobResult learn_transitions(
    std::span<const core::Demonstration> demos, const io::DvpfConfig& config,
    const std::function<void(const core::TransitionEpochReport&)>& progress) {
  for (const core::Demonstration& d : demos) {
    if (std::abs(d.dt_s - config.dt_s) > 1e-12 * config.dt_s) {
      std::ostringstream msg;
      msg << "demonstration '" << d.name << "' has dt_s " << d.dt_s << ", the config "
          << config.dt_s;
      throw std::invalid_argument(msg.str());
    }
  }
  const core::Lattice lattice(config.lattice);
  TransitionJobResult r;
  r.model.lattice = config.lattice;
  r.model.dt_s = config.dt_s;
  r.model.scale = core::ActionScale::from_lattice(lattice, config.dt_s);
  const core::ActionBasis basis(r.model.scale);
  // Samples per demonstration, so each can be matched with its action and near-zero actions
  // dropped (see DvpfConfig::min_speed_mps).
  std::vector<core::TransitionSample> samples;
  for (const core::Demonstration& d : demos) {
    const core::SampleSet one = core::make_transition_samples(lattice, basis, {&d, 1});
    r.clamped_states += one.clamped_states;
    for (std::size_t t = 0; t < one.samples.size(); ++t) {
      const core::Velocity4& a = d.action[t];
      if (a.head<3>().norm() < config.min_speed_mps && std::abs(a[3]) < config.min_yaw_rate_radps) {
        ++r.skipped_samples;
        continue;
      }
      samples.push_back(one.samples[t]);
    }
  }
  if (samples.empty()) {
    throw std::invalid_argument(
        "no training samples: demonstrations shorter than 2 steps or all actions near zero");
  }
  r.training_samples = samples.size();
  r.final_loss = std::numeric_limits<double>::quiet_NaN();
  r.model.transition = core::train_transition_model(lattice, samples, config.training,
                                                    [&](const core::TransitionEpochReport& e) {
                                                      r.final_loss = e.mean_loss;
                                                      if (progress) progress(e);
                                                    });
  r.table1 = core::evaluate_table1(lattice, basis, r.model.transition, demos);
  return r;
}

std::string format_table1(const core::Table1& t) {
  std::ostringstream out;
  char buf[64];
  out << "Table 1: cosine similarity between expected (learned) and executed velocity, x y z\n";
  out << "          ";
  for (const auto name : core::kActionNames) {
    std::snprintf(buf, sizeof(buf), "%8s", std::string(name).c_str());
    out << buf;
  }
  out << "     all\n";
  out << "cosine    ";
  for (std::size_t j = 0; j < core::kNumActions; ++j) {
    if (t.count[j] == 0) {
      std::snprintf(buf, sizeof(buf), "%8s", "-");
    } else {
      std::snprintf(buf, sizeof(buf), "%8.4f", t.cosine[j]);
    }
    out << buf;
  }
  if (t.samples == 0) {
    std::snprintf(buf, sizeof(buf), "%8s", "-");
  } else {
    std::snprintf(buf, sizeof(buf), "%8.4f", t.all);
  }
  out << buf << "\nsamples   ";
  for (std::size_t j = 0; j < core::kNumActions; ++j) {
    std::snprintf(buf, sizeof(buf), "%8zu", t.count[j]);
    out << buf;
  }
  std::snprintf(buf, sizeof(buf), "%8zu", t.samples);
  out << buf << '\n';
  return out.str();
}

void write_metrics_json(std::ostream& out, const TransitionJobResult& r,
                        const io::DvpfConfig& config) {
  io::JsonWriter j(out);
  const core::Table1& t = r.table1;
  j.begin_object();
  j.key("table1").begin_object();
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    j.key(core::kActionNames[a]);
    if (t.count[a] == 0) {
      j.null();
    } else {
      j.value(t.cosine[a]);
    }
  }
  j.key("all");
  if (t.samples == 0) {
    j.null();
  } else {
    j.value(t.all);
  }
  j.end_object();
  j.key("samples").value(static_cast<std::uint64_t>(t.samples));
  j.key("counts").begin_object();
  for (std::size_t a = 0; a < core::kNumActions; ++a) {
    j.key(core::kActionNames[a]).value(static_cast<std::uint64_t>(t.count[a]));
  }
  j.end_object();
  j.key("training_samples").value(static_cast<std::uint64_t>(r.training_samples));
  j.key("skipped_samples").value(static_cast<std::uint64_t>(r.skipped_samples));
  j.key("clamped_states").value(static_cast<std::uint64_t>(r.clamped_states));
  j.key("final_loss").value(r.final_loss);
  j.key("dt_s").value(config.dt_s);
  j.key("epochs").value(config.training.epochs);
  j.key("seed").value(static_cast<std::uint64_t>(config.training.seed));
  const auto axis = [&](const char* name, const core::AxisSpec& a) {
    j.key(name).begin_object();
    j.key("min_m").value(a.min_m).key("max_m").value(a.max_m).key("bins").value(a.bins);
    j.end_object();
  };
  j.key("lattice").begin_object();
  axis("x", config.lattice.x);
  axis("y", config.lattice.y);
  axis("z", config.lattice.z);
  j.key("yaw_bins").value(config.lattice.yaw_bins);
  j.end_object();
  j.end_object();
}

}  // namespace dvpf::learner
