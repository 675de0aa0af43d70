#include "trainer/assistance.h"
#include "trainer/session_runner.h"

namespace gl::trainer {

void NoAssistance::rescue(const std::string& reason) {
    throw SessionStalled("the robot needs a person: " + reason +
                         "; put it back in the arena's start zone, standing, and resume the session");
}

}  // namespace gl::trainer
