// IngestService: mapping workers' sessions and the maps they stream (docs/ingest.md).
#ifndef QSTRR_SERVER_INGEST_SERVICE_H_
#define QSTRR_SERVER_INGEST_SERVICE_H_

#include "ingest/map_ingest.h"
#include "ontology/store.h"
#include "qstrr/v1/ingest.grpc.pb.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {

class IngestService final : public v1::IngestService::Service {
 public:
  // Both borrowed; they outlive the service.
  IngestService(ingest::MapIngest* ingest, ontology::Store* store, const PageTokens* tokens,
                ShapeLimits shape_limits)
      : ingest_(ingest), store_(store), tokens_(tokens), shape_limits_(shape_limits) {}

  grpc::Status RegisterWorker(grpc::ServerContext*, const v1::RegisterWorkerRequest*,
                              v1::WorkerSession*) override;
  grpc::Status GetSession(grpc::ServerContext*, const v1::GetSessionRequest*,
                          v1::WorkerSession*) override;
  grpc::Status UploadMap(grpc::ServerContext*,
                         grpc::ServerReaderWriter<v1::MapChunkAck, v1::MapChunk>*) override;
  grpc::Status GetUpload(grpc::ServerContext*, const v1::GetUploadRequest*,
                         v1::UploadStatus*) override;
  grpc::Status GetMap(grpc::ServerContext*, const v1::GetMapRequest*,
                      grpc::ServerWriter<v1::MapChunk>*) override;
  grpc::Status DescribeMap(grpc::ServerContext*, const v1::GetMapRequest*, v1::MapInfo*) override;
  grpc::Status ListMaps(grpc::ServerContext*, const v1::ListMapsRequest*,
                        v1::ListMapsResponse*) override;
  grpc::Status SetReferenceMap(grpc::ServerContext*, const v1::SetReferenceMapRequest*,
                               v1::MapInfo*) override;
  grpc::Status GetReferenceMap(grpc::ServerContext*, const v1::GetReferenceMapRequest*,
                               v1::MapInfo*) override;
  grpc::Status DetectChanges(grpc::ServerContext*, const v1::DetectChangesRequest*,
                             v1::DetectChangesResponse*) override;
  grpc::Status ReportOpis(grpc::ServerContext*, const v1::ReportOpisRequest*,
                          v1::ReportOpisResponse*) override;
  grpc::Status SegmentMap(grpc::ServerContext*, const v1::SegmentMapRequest*,
                          v1::SegmentMapResponse*) override;
  grpc::Status ListObservations(grpc::ServerContext*, const v1::ListObservationsRequest*,
                                v1::ListObservationsResponse*) override;

 private:
  ingest::MapIngest* const ingest_;
  ontology::Store* const store_;
  const PageTokens* const tokens_;
  const ShapeLimits shape_limits_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_INGEST_SERVICE_H_
