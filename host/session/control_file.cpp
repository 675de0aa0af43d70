#include "session/control_file.h"
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace gl::session {

std::string control_path(const std::string& dir) { return (std::filesystem::path(dir) / "control").string(); }

void write_control_request(const std::string& dir, trainer::OperatorRequest r) {
    if (r == trainer::OperatorRequest::none) throw std::invalid_argument("no request to write");
    const std::string path = control_path(dir);
    const std::string tmp = path + ".tmp." + std::to_string(getpid());
    {
        std::ofstream out(tmp, std::ios::trunc);
        if (!out) throw std::runtime_error(tmp + ": cannot write the control file");
        out << trainer::to_string(r) << "\n";
        if (!out.flush()) throw std::runtime_error(tmp + ": write error");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path + ": " + ec.message());
}

void ControlFile::discard_stale() {
    std::error_code ec;
    std::filesystem::remove(control_path(dir_), ec);
}

trainer::OperatorRequest ControlFile::poll() {
    const std::string path = control_path(dir_);
    std::ifstream in(path);
    if (!in) return trainer::OperatorRequest::none;
    std::string word;
    in >> word;
    in.close();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    if (word == "pause") return trainer::OperatorRequest::pause;
    if (word == "resume") return trainer::OperatorRequest::resume;
    if (word == "stop") return trainer::OperatorRequest::stop;
    unknown_ = word;
    return trainer::OperatorRequest::none;
}

}  // namespace gl::session
