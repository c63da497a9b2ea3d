#include "dvpf/estimator/perception_node.hpp"

#include "dvpf/io/log.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::estimator {

PerceptionNode::PerceptionNode(const PerceptionParams& params, transport::Participant& participant)
    : params_(params), lattice_(params.lattice), voxelizer_(lattice_, params.voxelizer) {
  grid_pub_ = participant.create_publisher<msg::VoxelGrid>(topics::kVoxelGrid, topics::cloud_qos());
  transport::SubscriberOptions<msg::PointCloud> o;
  o.validate = false;  // per-point handling in the voxelizer
  o.on_message = [this](const msg::PointCloud& m) { on_cloud(m); };
  cloud_sub_ =
      participant.create_subscriber<msg::PointCloud>(topics::kCameraCloud, topics::cloud_qos(), o);
}

PerceptionNode::~PerceptionNode() { cloud_sub_.reset(); }

PerceptionNodeStats PerceptionNode::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void PerceptionNode::on_cloud(const msg::PointCloud& m) {
  msg::VoxelGrid grid;
  {
    std::lock_guard lock(mutex_);
    ++stats_.clouds_received;
    const VoxelizeResult r = voxelizer_.run(m);
    stats_.points_received += r.stats.points;
    stats_.points_non_finite += r.stats.non_finite;
    stats_.points_outside += r.stats.outside;
    if (!r.stats.accepted) {
      ++stats_.clouds_rejected;
      stats_.last_problem = r.stats.problem;
      io::log_warn("rejected cloud ", stats_.clouds_received, " (", stats_.clouds_rejected,
                   " so far): ", r.stats.problem);
      return;
    }
    msg::Header h = m.header;
    if (h.frame_id.empty()) h.frame_id = params_.common.frame_id;
    grid = to_voxel_grid(r, lattice_, h);
  }
  const bool ok = grid_pub_->publish(grid);
  std::lock_guard lock(mutex_);
  ++(ok ? stats_.grids_published : stats_.publish_failures);
}

}  // namespace dvpf::estimator
