// A background writer of checkpoints: a run hands it its newest state and goes on while the state is
// encoded, written and fsynced.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

namespace sges {

/// Writes the checkpoints of one run to one path, one at a time, on a thread of its own (started by the
/// first Offer). A run offers a state only when the writer is free (Busy() false), so that it never
/// serializes a state that would not be written: checkpoints come as fast as the disk allows, and the last
/// one is written on the caller's thread (WriteNow) once the background one has landed.
class CheckpointWriter {
 public:
  /// Writes to path; every checkpoint is envelope with the fields of the state offered added.
  explicit CheckpointWriter(std::string path, nlohmann::json envelope = nlohmann::json::object());
  /// Waits for the write in progress, then stops the thread; an error not yet thrown is dropped.
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  /// Returns true while a state offered is being written.
  bool Busy() const;
  /// Throws the error of a background write that failed (naming the file), once; then hands state to the
  /// writer thread. Throws std::logic_error if the writer is busy.
  void Offer(nlohmann::json state);
  /// Waits for the background write, throws its error if it failed, then writes state on this thread.
  void WriteNow(nlohmann::json state);
  /// Waits until the background write, if any, has ended.
  void Wait();
  /// Throws the error of a background write that failed, once (after Wait, of the last one).
  void ThrowIfFailed();
  /// Returns the number of checkpoints written, in the background and by WriteNow.
  std::int64_t written() const;
  /// Returns the path written.
  const std::string& path() const { return path_; }

 private:
  // The writer thread: writes each state handed over until told to quit.
  void Work();
  // Writes envelope_ with state's fields to path_ (atomically).
  void Write(nlohmann::json state) const;

  std::string path_;
  nlohmann::json envelope_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<nlohmann::json> pending_;  // handed over, not yet written
  bool busy_ = false;                      // pending_ set or being written
  bool quit_ = false;
  std::exception_ptr error_;
  std::int64_t written_ = 0;
  std::thread thread_;
};

}  // namespace sges
