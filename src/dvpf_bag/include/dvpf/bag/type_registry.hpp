// Type names and message definitions of the types in a bag.
//
// Names: a bag records types by their ROS 2 style name ("dvpf_msgs/msg/PoseStamped"), which a
// ROS 2 user recognises; the DDS type name on the wire ("dvpf_msgs::PoseStamped") is recovered
// by the inverse rule (module::Type <-> module/msg/Type) and also kept in the definition text.
//
// Definitions: the IDL of each DVPF type (its struct and every struct it uses, as written in
// src/dvpf_idl/idl, embedded at build time) in rosbag2's "ros2idl" encoding: one section per
// struct, each introduced by a line of 80 '=' and "IDL: module/msg/Name". The hash
// ("DVPF01_" + SHA-256 hex) covers the structs with comments removed and white space collapsed,
// so a comment edit keeps it and a changed field changes it: play compares the hash in the bag
// with this build's and refuses a changed type by name.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dvpf::bag {

/// "dvpf_msgs::PoseStamped" -> "dvpf_msgs/msg/PoseStamped"; "a::b::C" -> "a/b/C"; ROS 2's own
/// DDS names ("pkg::msg::dds_::T_") -> "pkg/msg/T"; a name without "::" stays as it is.
std::string ros_type_name(std::string_view dds_name);
/// The inverse: "dvpf_msgs/msg/PoseStamped" -> "dvpf_msgs::PoseStamped" (module/msg/T ->
/// module::T); other names: '/' -> "::".
std::string dds_type_name(std::string_view ros_name);

struct TypeDefinition {
  std::string ros_name;  ///< "dvpf_msgs/msg/PoseStamped"
  std::string dds_name;  ///< "dvpf_msgs::PoseStamped"
  std::string encoding;  ///< "ros2idl"
  std::string text;      ///< the IDL sections (see above)
  std::string hash;      ///< "DVPF01_<sha256 hex>"
};

/// This build's definition of a DVPF type (by DDS or ROS name), nullopt for other types.
std::optional<TypeDefinition> definition_of(std::string_view type_name);
/// The DDS type name written in a definition's text ("// DDS type name: X"), if any.
std::optional<std::string> dds_name_in_definition(std::string_view text);

/// SHA-256 of bytes, lowercase hex.
std::string sha256_hex(std::string_view bytes);

}  // namespace dvpf::bag
