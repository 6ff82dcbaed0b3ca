// WatchEvents without a thread per watcher. A stream catches up from the store a page at a
// time until the event hub's window reaches back to its cursor, then subscribes and is fed from
// memory (reasoner/event_hub.h). Its steps (a page read, a poll of the subscription, the start
// of a write) run on a shared WorkQueue; between them it holds no thread: a write in flight
// resumes it when done, and an idle subscription when a matching event is published.
#ifndef QSTRR_SERVER_WATCH_STREAM_H_
#define QSTRR_SERVER_WATCH_STREAM_H_

#include "grpcpp/server_context.h"
#include "grpcpp/support/server_callback.h"
#include "qstrr/v1/event.pb.h"
#include "reasoner/knowledge_base.h"
#include "server/work_queue.h"

namespace qstrr::server {

// A reactor for one WatchEvents call; it deletes itself when the call is done and its last
// step has run. `kb` and `work` are borrowed and outlive the call (the server waits for its
// calls, then drains `work`, before they go).
grpc::ServerWriteReactor<v1::WatchEventsResponse>* NewWatchStream(
    grpc::CallbackServerContext* context, const v1::WatchEventsRequest& request,
    reasoner::KnowledgeBase* kb, WorkQueue* work);

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_WATCH_STREAM_H_
