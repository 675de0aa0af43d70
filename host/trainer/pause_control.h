// The operator's hold on a running session (issue 14 item 7): `gaitlab pause DIR`,
// `gaitlab resume-paused DIR` and `gaitlab stop DIR` reach the session through an
// OperatorControl that the session polls before each trial and while it is paused
// (session/control_file.h: a request file in DIR). SIGINT stops it the same way.
#pragma once

namespace gl::trainer {

enum class OperatorRequest { none, pause, resume, stop };
const char* to_string(OperatorRequest r);

class OperatorControl {
public:
    virtual ~OperatorControl() = default;
    // The request made since the last poll (each request is seen once).
    virtual OperatorRequest poll() = 0;
};

}  // namespace gl::trainer
