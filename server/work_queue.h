// A few threads that run short tasks in the order they were scheduled: the watchers' streams
// (server/watch_stream.h) run their steps here, so a thousand watchers share these threads
// instead of holding one each.
//
// Thread safety: thread-safe. Destruction runs the tasks scheduled until then and joins.
#ifndef QSTRR_SERVER_WORK_QUEUE_H_
#define QSTRR_SERVER_WORK_QUEUE_H_

#include <deque>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/functional/any_invocable.h"
#include "absl/synchronization/mutex.h"

namespace qstrr::server {

class WorkQueue {
 public:
  explicit WorkQueue(int threads);
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // Runs `task` on one of the threads. Tasks may schedule more; after destruction has begun,
  // those run too before it returns.
  void Schedule(absl::AnyInvocable<void() &&> task);

 private:
  void Run();
  bool ReadyLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return stopping_ || !tasks_.empty();
  }

  absl::Mutex mu_;
  std::deque<absl::AnyInvocable<void() &&>> tasks_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_WORK_QUEUE_H_
