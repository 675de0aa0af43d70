// Wall-clock timestamps for the journal and the status file: what an operator reads to know
// when a trial, a pause or a fault happened.
#pragma once
#include <chrono>
#include <string>

namespace gl::trainer {

// UTC as ISO 8601 with milliseconds, e.g. 2026-12-20T01:02:03.456Z.
std::string utc_timestamp(std::chrono::system_clock::time_point t);
inline std::string utc_timestamp() { return utc_timestamp(std::chrono::system_clock::now()); }

}  // namespace gl::trainer
