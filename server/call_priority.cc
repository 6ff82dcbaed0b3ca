#include "server/call_priority.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <utility>

namespace qstrr::server {
namespace {

// Sets the calling thread's nice value to `target` unless it is there already (or lower in
// priority), once per thread. A thread that gRPC starts from a lowered one inherits its value:
// the target is absolute, so it is not lowered twice. Best effort: a failure (a sandbox that
// forbids it) leaves the thread as it was.
void LowerThisThread(int target) {
  thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
  const id_t tid = static_cast<id_t>(::gettid());
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if ((now == -1 && errno != 0) || now >= target) return;
  ::setpriority(PRIO_PROCESS, tid, target);
}

class Lowering final : public grpc::experimental::Interceptor {
 public:
  explicit Lowering(int target) : target_(target) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // Every hook of a sync call runs on the pool thread that serves it.
    LowerThisThread(target_);
    methods->Proceed();
  }

 private:
  const int target_;
};

class Factory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  // The target is `nice` above the value of the thread that builds the server (qstrrd's main).
  Factory(int nice, std::vector<std::string> callback_methods)
      : nice_(nice),
        target_(std::min(19, ::getpriority(PRIO_PROCESS, 0) + nice)),
        callback_methods_(std::move(callback_methods)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    if (nice_ <= 0 || std::find(callback_methods_.begin(), callback_methods_.end(),
                                info->method()) != callback_methods_.end()) {
      return nullptr;
    }
    return new Lowering(target_);
  }

 private:
  const int nice_;
  const int target_;
  const std::vector<std::string> callback_methods_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewCallPriorityFactory(
    int nice, std::vector<std::string> callback_methods) {
  return std::make_unique<Factory>(nice, std::move(callback_methods));
}

}  // namespace qstrr::server
