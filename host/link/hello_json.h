// HELLO contents as JSON (for `gaitlab info` and the journal).
#pragma once
#include <nlohmann/json.hpp>

#include "protocol/messages.h"

namespace gl::link {
nlohmann::ordered_json hello_to_json(const proto::HelloBody& h);
}
