// What the session may ask of the world around the robot beyond the trials: a rescue (someone,
// or the sim world's experimenter standing in for a person, carries the robot back into the
// arena, e.g. after a fall or a homing walk that failed), and the log of every such carry. Each
// carry is a human intervention: the session counts it and journals it (an `events` row of
// kind `intervention`, docs/journal.md). The rig implements it: the sim world carries the robot
// and logs every carry of its experimenter; on real hardware a rescue needs a person.
#pragma once
#include <functional>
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

// A rescue as a pause of the session. With a pause set (the FaultSupervisor's person_needed),
// rescue() announces it like any other pause (journal, status file, notification, servos
// released): where `inner` carries (the sim world's experimenter) it does so at once and the
// session resumes; where nobody is at hand (real hardware) the session waits until the
// operator resumes it, having put the robot back, and that carry is counted. Without a pause
// (no supervisor) it is `inner` itself.
class PausingAssistance : public Assistance {
public:
    // pause(reason, carry): the pause; carry (empty where nobody carries) is done during it.
    // Returns false when the session is to stop instead.
    using Pause = std::function<bool(const std::string& reason, const std::function<void()>& carry)>;
    PausingAssistance(Assistance& inner, bool inner_carries) : inner_(inner), inner_carries_(inner_carries) {}
    void set_pause(Pause pause) { pause_ = std::move(pause); }
    void rescue(const std::string& reason) override;
    std::vector<Intervention> take_interventions() override;

private:
    Assistance& inner_;
    bool inner_carries_;
    Pause pause_;
    std::vector<Intervention> carried_;  // rescues by a person during a pause
};

}  // namespace gl::trainer
