#include "trainer/assistance.h"
#include "trainer/session_runner.h"

namespace gl::trainer {

void NoAssistance::rescue(const std::string& reason) {
    throw SessionStalled("the robot needs a person: " + reason +
                         "; put it back in the arena's start zone, standing, and resume the session");
}

void PausingAssistance::rescue(const std::string& reason) {
    if (!pause_) {
        inner_.rescue(reason);
        return;
    }
    if (inner_carries_) {
        pause_(reason, [&] { inner_.rescue(reason); });
        return;
    }
    if (pause_(reason, {})) carried_.push_back({"rescue by a person: " + reason, "{\"by\":\"the operator\"}"});
}

std::vector<Intervention> PausingAssistance::take_interventions() {
    std::vector<Intervention> out = inner_.take_interventions();
    out.insert(out.end(), carried_.begin(), carried_.end());
    carried_.clear();
    return out;
}

}  // namespace gl::trainer
