#include "coop/io/interrupt.hpp"

#include <pthread.h>
#include <unistd.h>

namespace coop::io {

namespace {

volatile std::sig_atomic_t g_signal = 0;

/// Seconds a run has to stop after the first SIGINT/SIGTERM before the signal takes its
/// default action (a computation that cannot poll the flag, e.g. inside Simbody).
constexpr unsigned kGraceSeconds = 5;

extern "C" void onInterrupt(int signal) {
  if (g_signal == 0) ::alarm(kGraceSeconds);
  g_signal = signal;
}

extern "C" void onGraceExpired(int) {
  const int signal = g_signal != 0 ? static_cast<int>(g_signal) : SIGTERM;
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking poll/read returns EINTR
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
  struct sigaction grace {};
  grace.sa_handler = onGraceExpired;
  sigemptyset(&grace.sa_mask);
  sigaction(SIGALRM, &grace, &previous_alarm_);
}

InterruptGuard::~InterruptGuard() {
  ::alarm(0);
  sigaction(SIGALRM, &previous_alarm_, nullptr);
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

int interruptSignal() {
  return static_cast<int>(g_signal);
}

std::string signalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

Interrupted::Interrupted(int signal, const std::string& what)
    : std::runtime_error(what), signal_(signal) {}

SignalBlock::SignalBlock() {
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGALRM);
  pthread_sigmask(SIG_BLOCK, &block, &previous_);
}

SignalBlock::~SignalBlock() {
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

}  // namespace coop::io
