// The requests `qstrr import ifc` sends (a new building's CreateEntities, a revision's
// ApplyChanges) and its read of a stored building; also used by bench/ifc_import_bench.
#ifndef QSTRR_CLIENTS_CLI_IMPORT_REQUEST_H_
#define QSTRR_CLIENTS_CLI_IMPORT_REQUEST_H_

#include "bim/import_plan.h"
#include "bim/revision.h"
#include "clients/cli/command.h"
#include "ontology/time.h"
#include "google/protobuf/timestamp.pb.h"
#include "qstrr/v1/entity.pb.h"

namespace qstrr::cli {

// The entities of an import plan (bim/import_plan.h) and, holding from `valid_time`, its
// relations: one transaction.
v1::CreateEntitiesRequest ToCreateEntitiesRequest(const bim::ImportPlan& plan,
                                                  const google::protobuf::Timestamp& valid_time);

// The building as stored: its members' newest versions (with shapes) and its relations. On an
// RPC error, `*rpc` holds it, and the status returned has its code and message, naming the call.
absl::StatusOr<bim::StoredBuilding> ReadStoredBuilding(Context& ctx, const std::string& building,
                                                       grpc::Status* rpc);

// The ApplyChanges request of a revision from `valid_time` (`valid_ns` the same) on: relations
// that end are retracted and asserted again with their end (or only retracted when they began
// then).
v1::ApplyChangesRequest ToApplyChangesRequest(const bim::Revision& r,
                                              const google::protobuf::Timestamp& valid_time,
                                              ontology::TimeNs valid_ns);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_IMPORT_REQUEST_H_
