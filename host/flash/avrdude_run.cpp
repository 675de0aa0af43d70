#include "flash/avrdude_run.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace gl::flash {

RunEnd run_avrdude(const std::vector<std::string>& args, const RunLimits& limits, AvrdudeLog& log,
                   const std::function<void(std::string_view)>& echo) {
    using clock = std::chrono::steady_clock;
    if (args.empty()) throw std::invalid_argument("run_avrdude: no program");
    int pipefd[2];
    if (pipe(pipefd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const auto t0 = clock::now();
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        dup2(pipefd[1], STDOUT_FILENO);
        dup2(pipefd[1], STDERR_FILENO);
        close(pipefd[0]);
        close(pipefd[1]);
        std::vector<char*> argv;
        argv.reserve(args.size() + 1);
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        std::fprintf(stderr, "gaitlab: cannot run %s: %s\n", argv[0], std::strerror(errno));
        _exit(127);
    }
    close(pipefd[1]);
    fcntl(pipefd[0], F_SETFL, fcntl(pipefd[0], F_GETFL) | O_NONBLOCK);

    RunEnd end;
    uint64_t seen = log.progress();
    auto last_progress = clock::now();
    bool eof = false, exited = false;
    int st = 0;
    auto seconds = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
    auto drain = [&] {
        char buf[512];
        for (;;) {
            ssize_t n = read(pipefd[0], buf, sizeof buf);
            if (n > 0) {
                const std::string_view chunk(buf, size_t(n));
                log.feed(chunk);
                if (echo) echo(chunk);
                continue;
            }
            if (n == 0) eof = true;
            return;
        }
    };
    while (!eof && !exited) {
        pollfd p{pipefd[0], POLLIN, 0};
        poll(&p, 1, 100);
        drain();
        if (waitpid(pid, &st, WNOHANG) == pid) exited = true;
        const auto now = clock::now();
        if (log.progress() != seen) {
            seen = log.progress();
            last_progress = now;
        }
        if (exited || eof) break;
        RunEnd::Limit hit = RunEnd::Limit::none;
        if (seconds(now - t0) > limits.total_s) hit = RunEnd::Limit::total;
        else if (seconds(now - last_progress) > limits.stall_s) hit = RunEnd::Limit::stall;
        if (hit != RunEnd::Limit::none) {
            end.limit = hit;
            end.limit_seconds = hit == RunEnd::Limit::total ? limits.total_s : limits.stall_s;
            kill(pid, SIGTERM);
            for (int i = 0; i < 20 && !exited; ++i) {
                if (waitpid(pid, &st, WNOHANG) == pid) exited = true;
                else usleep(100000);
            }
            if (!exited) {
                kill(pid, SIGKILL);
                waitpid(pid, &st, 0);
                exited = true;
            }
        }
    }
    if (!exited) waitpid(pid, &st, 0);
    // What it printed last; a child of its own holding the pipe open does not keep us here.
    for (int i = 0; i < 5 && !eof; ++i) {
        pollfd p{pipefd[0], POLLIN, 0};
        if (poll(&p, 1, 20) <= 0) break;
        drain();
    }
    close(pipefd[0]);
    log.finish();
    end.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    end.seconds = seconds(clock::now() - t0);
    return end;
}

}  // namespace gl::flash
