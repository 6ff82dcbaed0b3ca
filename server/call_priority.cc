#include "server/call_priority.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

namespace qstrr::server {
namespace {

// Raises the calling thread's nice value by `nice`, once per thread. Best effort: a failure
// (a sandbox that forbids it) leaves the thread as it was.
void LowerThisThread(int nice) {
  thread_local bool lowered = false;
  if (lowered) return;
  lowered = true;
  const id_t tid = static_cast<id_t>(::gettid());
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, tid);
  if (now == -1 && errno != 0) return;
  ::setpriority(PRIO_PROCESS, tid, std::min(19, now + nice));
}

class Lowering final : public grpc::experimental::Interceptor {
 public:
  explicit Lowering(int nice) : nice_(nice) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    // Every hook of a sync call runs on the pool thread that serves it.
    LowerThisThread(nice_);
    methods->Proceed();
  }

 private:
  const int nice_;
};

class Factory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  Factory(int nice, std::vector<std::string> callback_methods)
      : nice_(nice), callback_methods_(std::move(callback_methods)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    if (nice_ <= 0 || std::find(callback_methods_.begin(), callback_methods_.end(),
                                info->method()) != callback_methods_.end()) {
      return nullptr;
    }
    return new Lowering(nice_);
  }

 private:
  const int nice_;
  const std::vector<std::string> callback_methods_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewCallPriorityFactory(
    int nice, std::vector<std::string> callback_methods) {
  return std::make_unique<Factory>(nice, std::move(callback_methods));
}

}  // namespace qstrr::server
