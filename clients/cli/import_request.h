// The CreateEntities request `qstrr import ifc` sends for an import plan (bim/import_plan.h):
// the entities and, holding from `valid_time`, the relations; one transaction. Also used by
// bench/ifc_import_bench.
#ifndef QSTRR_CLIENTS_CLI_IMPORT_REQUEST_H_
#define QSTRR_CLIENTS_CLI_IMPORT_REQUEST_H_

#include "bim/import_plan.h"
#include "google/protobuf/timestamp.pb.h"
#include "qstrr/v1/entity.pb.h"

namespace qstrr::cli {

v1::CreateEntitiesRequest ToCreateEntitiesRequest(const bim::ImportPlan& plan,
                                                  const google::protobuf::Timestamp& valid_time);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_IMPORT_REQUEST_H_
