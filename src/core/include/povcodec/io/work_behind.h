// A second thread that runs tasks in the order posted (convert's write-behind, info's kd-tree
// check behind its reads).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>

#include "povcodec/error.h"

namespace povcodec {

// Work behind the calling thread: tasks run on a second thread, in the order posted, while the
// caller goes on. convert's write-behind: the map's writes run there while the calling thread
// reads and translates the next chunk. A page-cached 200 MB map costs about as
// much CPU in read(2) and the translation as in write(2), so the two overlap on two cores
// (tools/bench_convert.sh measures convert against cp). After a task fails the rest are
// skipped; drain() returns the first failure. The destructor drops what has not started and
// joins, so a conversion abandoned on a read error leaves no task running.
class WorkBehind {
 public:
  using Task = std::function<Result<void>()>;

  // Without a thread (none can be started: `ulimit -u`, a cgroup's pids.max) every task runs
  // at once in post(): slower, the same result.
  WorkBehind() {
    try {
      thread_ = std::thread([this] { loop(); });
    } catch (const std::system_error&) {
      inline_ = true;
    }
  }
  WorkBehind(const WorkBehind&) = delete;
  WorkBehind& operator=(const WorkBehind&) = delete;
  ~WorkBehind() {
    {
      std::lock_guard lock(mutex_);
      completed_ += tasks_.size();
      tasks_.clear();
      closing_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  // Queues a task; its ticket is for waitFor().
  uint64_t post(Task task) {
    std::lock_guard lock(mutex_);
    if (inline_) {
      if (!error_) {
        Result<void> r = task();
        if (!r) error_ = r.error();
      }
      ++completed_;
      return posted_++;
    }
    tasks_.push_back(std::move(task));
    wake_.notify_all();
    return posted_++;
  }

  // Returns once the task of `ticket` has run (or been skipped after a failure).
  void waitFor(uint64_t ticket) {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return completed_ > ticket; });
  }

  bool failed() {
    std::lock_guard lock(mutex_);
    return error_.has_value();
  }

  // Waits for every task posted; the first failure, if any.
  Result<void> drain() {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return completed_ == posted_; });
    if (error_) return povcodec::unexpected(*error_);
    return {};
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return closing_ || !tasks_.empty(); });
      if (tasks_.empty()) return;
      Task task = std::move(tasks_.front());
      tasks_.pop_front();
      if (!error_) {
        lock.unlock();
        Result<void> r;
        try {
          r = task();
        } catch (const std::exception& e) {  // out of memory: fail the conversion, not the process
          r = fail("", std::string("internal error: ") + e.what());
        }
        lock.lock();
        if (!r && !error_) error_ = r.error();
      }
      ++completed_;
      done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<Task> tasks_;
  uint64_t posted_ = 0, completed_ = 0;
  std::optional<Error> error_;
  bool closing_ = false;
  bool inline_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace povcodec
