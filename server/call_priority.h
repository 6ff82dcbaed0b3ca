// The ingest path first. qstrrd serves StreamPoses and WatchEvents from threads of their own
// (callback reactors, the stream's applying thread, the store's writer); every other call runs
// on gRPC's pool of sync threads. On a machine whose cores are all busy (twenty clients reading
// as fast as they can on two cores), the kernel shares the CPU between runnable threads
// equally, so a pool of busy readers takes nearly all of it from the one stream. This lowers the
// priority (raises the nice value) of each pool thread once, at the first call it serves: idle
// cores are used as before, and a busy machine serves the stream first. Linux does not let an
// unprivileged process raise a thread's priority back, so it is per thread, not per call: all
// calls of the pool (reads, and entity writes, whose commit is the writer's own) share it.
#ifndef QSTRR_SERVER_CALL_PRIORITY_H_
#define QSTRR_SERVER_CALL_PRIORITY_H_

#include <memory>
#include <string>
#include <vector>

#include "grpcpp/support/server_interceptor.h"

namespace qstrr::server {

// An interceptor factory that raises the nice value of the thread serving a call by `nice`
// (once per thread), for every method but `callback_methods` ("/package.Service/Method": those
// served by reactors, on gRPC's own threads, which must keep their priority).
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewCallPriorityFactory(
    int nice, std::vector<std::string> callback_methods);

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_CALL_PRIORITY_H_
