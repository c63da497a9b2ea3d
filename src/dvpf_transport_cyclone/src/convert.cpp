#include "convert.hpp"

namespace dvpf::transport::cyclone {

#define DVPF_CY_TO_FIELD(f) to_c(s.f, d.f, a);
#define DVPF_CY_FROM_FIELD(f) from_c(s.f, d.f);
#define DVPF_CY_DEF(T)                                                                         \
  void to_c(const msg::T& s, dvpf_msgs_##T& d, Arena& a) { DVPF_FIELDS_##T(DVPF_CY_TO_FIELD) } \
  void from_c(const dvpf_msgs_##T& s, msg::T& d) { DVPF_FIELDS_##T(DVPF_CY_FROM_FIELD) }
DVPF_MSG_ALL_TYPES(DVPF_CY_DEF)

}  // namespace dvpf::transport::cyclone
