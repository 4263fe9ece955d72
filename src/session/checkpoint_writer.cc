#include "sges/session/checkpoint_writer.h"

#include <signal.h>

#include <stdexcept>
#include <utility>

#include "sges/checkpoint.h"

namespace sges {

CheckpointWriter::CheckpointWriter(std::string path, nlohmann::json envelope)
    : path_(std::move(path)), envelope_(std::move(envelope)) {}

CheckpointWriter::~CheckpointWriter() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !busy_; });
    quit_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool CheckpointWriter::Busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

void CheckpointWriter::Offer(nlohmann::json state) {
  ThrowIfFailed();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) throw std::logic_error("CheckpointWriter::Offer: the writer is busy");
    pending_ = std::move(state);
    busy_ = true;
    if (!thread_.joinable()) {
      // The stop signals go to the run's thread, which checkpoints and exits; this one only writes.
      sigset_t block, old;
      sigemptyset(&block);
      sigaddset(&block, SIGINT);
      sigaddset(&block, SIGTERM);
      pthread_sigmask(SIG_BLOCK, &block, &old);
      thread_ = std::thread([this] { Work(); });
      pthread_sigmask(SIG_SETMASK, &old, nullptr);
    }
  }
  cv_.notify_all();
}

void CheckpointWriter::WriteNow(nlohmann::json state) {
  Wait();
  ThrowIfFailed();
  Write(std::move(state));
  std::lock_guard<std::mutex> lock(mutex_);
  ++written_;
}

void CheckpointWriter::Wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !busy_; });
}

void CheckpointWriter::ThrowIfFailed() {
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(error, error_);
  }
  if (error) std::rethrow_exception(error);
}

std::int64_t CheckpointWriter::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void CheckpointWriter::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return quit_ || pending_.has_value(); });
    if (!pending_) return;  // quit_, and nothing left to write
    nlohmann::json state = std::move(*pending_);
    pending_.reset();
    lock.unlock();
    std::exception_ptr error;
    try {
      Write(std::move(state));
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error) {
      if (!error_) error_ = error;  // the first failure is the one reported
    } else {
      ++written_;
    }
    busy_ = false;
    cv_.notify_all();
  }
}

void CheckpointWriter::Write(nlohmann::json state) const {
  nlohmann::json doc = envelope_;
  doc.update(state);
  WriteCheckpoint(path_, doc);
}

}  // namespace sges
