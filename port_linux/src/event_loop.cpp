#include "auvplan/port_linux/event_loop.h"

#include <poll.h>
#include <pthread.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>

namespace auvplan::port_linux {

EventLoop::~EventLoop() { close(); }

void EventLoop::close() {
  if (timer_fd_ >= 0) ::close(timer_fd_);
  if (signal_fd_ >= 0) ::close(signal_fd_);
  timer_fd_ = -1;
  signal_fd_ = -1;
  can_fd_ = -1;
  if (mask_saved_) pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  mask_saved_ = false;
}

Status EventLoop::init(int can_fd, std::uint32_t tick_period_us) {
  close();
  stopped_ = false;
  stop_signal_ = 0;
  missed_ticks_ = 0;

  sigset_t stop_set;
  sigemptyset(&stop_set);
  sigaddset(&stop_set, SIGINT);
  sigaddset(&stop_set, SIGTERM);
  const int rc = pthread_sigmask(SIG_BLOCK, &stop_set, &old_mask_);
  if (rc != 0) return Status::from_errno("event loop: pthread_sigmask(SIGINT|SIGTERM)", rc);
  mask_saved_ = true;

  signal_fd_ = signalfd(-1, &stop_set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (signal_fd_ < 0) {
    const int err = errno;
    close();
    return Status::from_errno("event loop: signalfd", err);
  }
  if (tick_period_us > 0) {
    timer_fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (timer_fd_ < 0) {
      const int err = errno;
      close();
      return Status::from_errno("event loop: timerfd_create(CLOCK_MONOTONIC)", err);
    }
    itimerspec spec{};
    spec.it_interval.tv_sec = static_cast<time_t>(tick_period_us / 1000000U);
    spec.it_interval.tv_nsec = static_cast<long>((tick_period_us % 1000000U) * 1000U);
    spec.it_value = spec.it_interval;
    if (timerfd_settime(timer_fd_, 0, &spec, nullptr) != 0) {
      const int err = errno;
      close();
      return Status::from_errno("event loop: timerfd_settime", err);
    }
  }
  can_fd_ = can_fd;
  return Status::ok_status();
}

bool EventLoop::wait_tick() {
  if (timer_fd_ < 0) return false;
  for (;;) {
    pollfd fd{timer_fd_, POLLIN, 0};
    const int ready = ::poll(&fd, 1, -1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready != 1 || (fd.revents & POLLIN) == 0) return false;
    std::uint64_t expirations = 0;
    const ssize_t r = ::read(timer_fd_, &expirations, sizeof expirations);
    if (r < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (r != static_cast<ssize_t>(sizeof expirations) || expirations == 0) return false;
    missed_ticks_ += expirations - 1U;
    return true;
  }
}

Wakeup EventLoop::wait(int timeout_ms) {
  Wakeup w;
  if (stopped_) {
    w.stop = true;
    w.stop_signal = stop_signal_;
    timeout_ms = 0;  // still report CAN data and ticks that are ready
  }
  pollfd fds[3];
  nfds_t n = 0;
  int can_slot = -1;
  int timer_slot = -1;
  int signal_slot = -1;
  if (can_fd_ >= 0) {
    can_slot = static_cast<int>(n);
    fds[n++] = pollfd{can_fd_, POLLIN, 0};
  }
  if (timer_fd_ >= 0) {
    timer_slot = static_cast<int>(n);
    fds[n++] = pollfd{timer_fd_, POLLIN, 0};
  }
  if (signal_fd_ >= 0) {
    signal_slot = static_cast<int>(n);
    fds[n++] = pollfd{signal_fd_, POLLIN, 0};
  }
  const int ready = ::poll(fds, n, timeout_ms);
  if (ready < 0) {
    if (errno != EINTR) w.error = true;
    return w;
  }
  if (ready == 0) return w;

  if (can_slot >= 0) {
    const short re = fds[can_slot].revents;
    if ((re & POLLIN) != 0) w.can_readable = true;
    if ((re & (POLLERR | POLLHUP | POLLNVAL)) != 0) w.error = true;
  }
  if (timer_slot >= 0 && (fds[timer_slot].revents & POLLIN) != 0) {
    std::uint64_t expirations = 0;
    if (::read(timer_fd_, &expirations, sizeof expirations) ==
            static_cast<ssize_t>(sizeof expirations) &&
        expirations > 0) {
      w.tick = true;
      w.ticks = expirations;
      missed_ticks_ += expirations - 1U;
    }
  }
  if (signal_slot >= 0 && (fds[signal_slot].revents & POLLIN) != 0) {
    signalfd_siginfo info{};
    if (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      stopped_ = true;
      stop_signal_ = static_cast<int>(info.ssi_signo);
      w.stop = true;
      w.stop_signal = stop_signal_;
    }
  }
  return w;
}

}  // namespace auvplan::port_linux
