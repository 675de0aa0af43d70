// What the session may ask of the world around the robot beyond the trials: a rescue (someone,
// or the sim world's experimenter standing in for a person, carries the robot back into the
// arena, e.g. after a fall or a homing walk that failed), and the log of every such carry. Each
// carry is a human intervention: the session counts it and journals it (an `events` row of
// kind `intervention`, docs/journal.md). The rig implements it: the sim world carries the robot
// and logs every carry of its experimenter; on real hardware a rescue needs a person.
#pragma once
#include <string>
#include <vector>

namespace gl::trainer {

// One carry of the robot, as the world reports it.
struct Intervention {
    std::string reason;       // one line for people, e.g. "rescue: homing made no progress"
    std::string detail_json;  // a JSON object: where the robot was and where it went, the world's time
};

class Assistance {
public:
    virtual ~Assistance() = default;
    // Gets the robot back to the start zone, standing, by someone's hand. Returns when it is
    // there; throws (e.g. SessionStalled) when nobody can do it now.
    virtual void rescue(const std::string& reason) = 0;
    // Every carry performed since the last call (rescues and any the world made on its own),
    // oldest first.
    virtual std::vector<Intervention> take_interventions() = 0;
};

// No one at hand: rescue() throws std::runtime_error naming what is needed; nothing is carried.
class NoAssistance : public Assistance {
public:
    void rescue(const std::string& reason) override;
    std::vector<Intervention> take_interventions() override { return {}; }
};

}  // namespace gl::trainer
