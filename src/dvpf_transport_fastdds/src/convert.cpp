#include "convert.hpp"

namespace dvpf::transport::fastdds {

#define DVPF_FD_TO_FIELD(f) to_fd(s.f, d.f());
#define DVPF_FD_FROM_FIELD(f) from_fd(s.f(), d.f);
#define DVPF_FD_DEF(T)                                                                 \
  void to_fd(const msg::T& s, ::dvpf_msgs::T& d) { DVPF_FIELDS_##T(DVPF_FD_TO_FIELD) } \
  void from_fd(::dvpf_msgs::T& s, msg::T& d) { DVPF_FIELDS_##T(DVPF_FD_FROM_FIELD) }
DVPF_MSG_ALL_TYPES(DVPF_FD_DEF)

}  // namespace dvpf::transport::fastdds
