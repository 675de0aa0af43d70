// Runs the gaitlab-emu program as a child with pipes on stdin/stdout, the way a script or the
// host tools would: first stdout line = pty path; in --stepped mode `step <us>` -> `t <now>`.
#pragma once
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace emu_test {

class EmuProcess {
public:
    explicit EmuProcess(std::vector<std::string> args) {
        int in[2], out[2];
        if (::pipe(in) != 0 || ::pipe(out) != 0) return;
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_adddup2(&fa, in[0], STDIN_FILENO);
        posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
        posix_spawn_file_actions_addclose(&fa, in[1]);
        posix_spawn_file_actions_addclose(&fa, out[0]);
        args.insert(args.begin(), GAITLAB_EMU_EXE);
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (posix_spawn(&pid_, GAITLAB_EMU_EXE, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
        posix_spawn_file_actions_destroy(&fa);
        ::close(in[0]);
        ::close(out[1]);
        to_child_ = in[1];
        from_child_ = out[0];
    }
    ~EmuProcess() {
        if (to_child_ >= 0) ::close(to_child_);
        if (pid_ > 0 && !exited_) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
        if (from_child_ >= 0) ::close(from_child_);
    }
    bool started() const { return pid_ > 0; }

    // One line of the child's stdout, without the newline; empty on timeout/EOF.
    std::string read_line(int timeout_ms = 5000) {
        for (;;) {
            const size_t nl = buf_.find('\n');
            if (nl != std::string::npos) {
                std::string line = buf_.substr(0, nl);
                buf_.erase(0, nl + 1);
                return line;
            }
            pollfd p{from_child_, POLLIN, 0};
            if (::poll(&p, 1, timeout_ms) <= 0) return "";
            char tmp[512];
            const ssize_t n = ::read(from_child_, tmp, sizeof tmp);
            if (n <= 0) return "";
            buf_.append(tmp, static_cast<size_t>(n));
        }
    }
    void write_line(const std::string& s) {
        const std::string l = s + "\n";
        (void)!::write(to_child_, l.data(), l.size());
    }
    // Sends `step <us>` and returns the child's answer.
    std::string step(uint64_t us) {
        write_line("step " + std::to_string(us));
        return read_line();
    }
    // Sends sig to the child (SIGSTOP / SIGCONT: the host stalls the emulator).
    void signal(int sig) { ::kill(pid_, sig); }
    // Signals the child and waits for it; returns its exit status (-1 if it did not exit).
    int stop(int sig = SIGTERM, int timeout_ms = 5000) {
        ::kill(pid_, sig);
        for (int waited = 0; waited < timeout_ms; waited += 10) {
            int status = 0;
            if (::waitpid(pid_, &status, WNOHANG) == pid_) {
                exited_ = true;
                return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            }
            ::usleep(10000);
        }
        return -1;
    }

private:
    pid_t pid_ = -1;
    int to_child_ = -1;
    int from_child_ = -1;
    bool exited_ = false;
    std::string buf_;
};

}  // namespace emu_test
