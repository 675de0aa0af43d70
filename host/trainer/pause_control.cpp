#include "trainer/pause_control.h"

namespace gl::trainer {

const char* to_string(OperatorRequest r) {
    switch (r) {
    case OperatorRequest::none: return "none";
    case OperatorRequest::pause: return "pause";
    case OperatorRequest::resume: return "resume";
    case OperatorRequest::stop: return "stop";
    }
    return "?";
}

}  // namespace gl::trainer
