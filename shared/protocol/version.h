// Protocol version. The major number changes when a frame an old peer would accept changes
// meaning (a field moves, a unit changes, a message is removed); the minor number changes when
// something is only added (a new message type, a new capability bit). A host must refuse a
// device whose major differs; any minor difference is compatible.
#pragma once
#include <stdint.h>

namespace gl {
namespace proto {

constexpr uint8_t kProtocolMajor = 1;
constexpr uint8_t kProtocolMinor = 2;

// True when a peer reporting this major version can be talked to.
constexpr bool version_compatible(uint8_t peer_major) { return peer_major == kProtocolMajor; }

}  // namespace proto
}  // namespace gl
