// The perception node: topics::kCameraCloud (msg::PointCloud, sensor QoS) -> Voxelizer ->
// topics::kVoxelGrid (msg::VoxelGrid on the planning lattice, sensor QoS), same stamp.
//
// The cloud subscriber does not run the transport's validation (it would drop a whole cloud
// for one NaN point): the voxelizer drops and counts non-finite points itself, and rejects
// malformed or oversize clouds (counted, logged).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "dvpf/estimator/params.hpp"
#include "dvpf/estimator/voxelizer.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::estimator {

struct PerceptionNodeStats {
  std::uint64_t clouds_received = 0;
  std::uint64_t clouds_rejected = 0;  ///< oversize or malformed
  std::uint64_t points_received = 0;
  std::uint64_t points_non_finite = 0;
  std::uint64_t points_outside = 0;
  std::uint64_t grids_published = 0;
  std::uint64_t publish_failures = 0;
  std::string last_problem;
};

class PerceptionNode {
 public:
  /// The participant must outlive the node. Throws TransportError or std::invalid_argument.
  PerceptionNode(const PerceptionParams& params, transport::Participant& participant);
  ~PerceptionNode();
  PerceptionNode(const PerceptionNode&) = delete;
  PerceptionNode& operator=(const PerceptionNode&) = delete;
  PerceptionNodeStats stats() const;
  /// The cloud handler (public for tests).
  void on_cloud(const msg::PointCloud& m);

 private:
  PerceptionParams params_;
  core::Lattice lattice_;
  mutable std::mutex mutex_;
  Voxelizer voxelizer_;
  PerceptionNodeStats stats_;
  std::unique_ptr<transport::Publisher<msg::VoxelGrid>> grid_pub_;
  std::unique_ptr<transport::Subscriber<msg::PointCloud>> cloud_sub_;
};

}  // namespace dvpf::estimator
