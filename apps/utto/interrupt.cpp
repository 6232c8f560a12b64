#include "interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <thread>

#include "utto/io/uncommitted_outputs.hpp"

namespace utto::app {
namespace {

int g_signal_pipe[2] = {-1, -1};

// Async-signal-safe: only hands the signal number to the watcher thread.
extern "C" void ForwardSignal(int signal_number) {
    const auto s = static_cast<unsigned char>(signal_number);
    [[maybe_unused]] const ssize_t n = ::write(g_signal_pipe[1], &s, 1);
}

}  // namespace

void RemoveOutputsOnInterrupt() {
    if (::pipe(g_signal_pipe) != 0) return;
    std::thread([] {
        unsigned char s = 0;
        while (::read(g_signal_pipe[0], &s, 1) != 1) {
        }
        io::RemoveUncommittedOutputs();
        constexpr char kMessage[] = "[error] interrupted: uncommitted outputs removed\n";
        [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
        ::_exit(128 + s);
    }).detach();
    struct sigaction action {};
    action.sa_handler = ForwardSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

}  // namespace utto::app
