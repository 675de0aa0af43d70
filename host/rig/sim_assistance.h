// The sim world's Assistance (trainer/assistance.h): a rescue is the sim's experimenter carrying
// the robot back to the start pose, standing; every carry it makes (rescues, and its own with
// --experimenter) comes back from take_interventions() with the reason and where the robot was,
// so the session counts and journals each one as a human intervention.
#pragma once
#include "trainer/assistance.h"

namespace gl::simworld {
class SimWorld;
}

namespace gl::rig {

class SimAssistance final : public trainer::Assistance {
public:
    explicit SimAssistance(simworld::SimWorld& world) : world_(world) {}
    void rescue(const std::string& reason) override;
    std::vector<trainer::Intervention> take_interventions() override;

private:
    simworld::SimWorld& world_;
};

}  // namespace gl::rig
