// Ingest of maps from mapping workers (../shared/DESIGN.md, "ingest/"): worker sessions with
// per-session sequence numbers, and map uploads in chunks of packed little-endian arrays,
// checked (array lengths, finite numbers, each chunk's CRC-32, the point count and the whole
// upload's CRC-32 at its last chunk) before the store keeps them. docs/ingest.md.
//
// Thread safety: thread-safe (the store serialises what must be).
#ifndef QSTRR_INGEST_MAP_INGEST_H_
#define QSTRR_INGEST_MAP_INGEST_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "ingest/change_detection.h"
#include "ingest/segment.h"
#include "ontology/store.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::ingest {

struct MapIngestOptions {
  // Larger maps are RESOURCE_EXHAUSTED at their first chunk, before anything is stored.
  int64_t max_map_points = 500'000'000;
};

// CRC-32 (zlib's) of the chunk's arrays in order: xyz, normals, intensity, labels.
uint32_t ChunkCrc32(absl::string_view xyz, absl::string_view normals,
                    absl::string_view intensity, absl::string_view labels);

struct ChangeCandidate {
  int64_t point_count = 0;
  float min[3], max[3], centroid[3];
  std::vector<float> hull;  // the convex hull's vertices, packed x, y, z (empty: flat or tiny)
  std::vector<float> xyz;   // the points
};

struct Changes {
  std::string reference_map_id;
  std::vector<ChangeCandidate> appeared;
  std::vector<ChangeCandidate> disappeared;
  int64_t opi_points = 0;
  int64_t missing_points = 0;
};

// The most changed points DetectChanges returns.
inline constexpr int64_t kMaxChangedPoints = 2'000'000;

class MapIngest {
 public:
  // `store` and `kb` (over the same store) are borrowed and outlive the ingest.
  MapIngest(ontology::Store* store, reasoner::KnowledgeBase* kb, MapIngestOptions options)
      : store_(store), kb_(kb), options_(options) {}

  // INVALID_ARGUMENT for an empty or malformed id or frame.
  absl::StatusOr<ontology::WorkerSession> RegisterWorker(const std::string& worker_id,
                                                         const std::string& robot_id,
                                                         const std::string& map_frame);
  absl::StatusOr<ontology::WorkerSession> GetSession(const std::string& session_id);

  // Checks and stores a chunk; `chunk.crc32` is the client's checksum of its arrays (points,
  // points_so_far, crc_so_far and commit_map_id are filled here). A retried message (its seq
  // applied already) gets what it got then. Errors name the chunk and, for bad numbers, the
  // point: INVALID_ARGUMENT (lengths, NaN or infinite numbers, a checksum that does not
  // match, an empty map, the last chunk with fewer points than the header says),
  // RESOURCE_EXHAUSTED (over max_map_points), and the store's (unknown session, gaps, chunks
  // out of order).
  absl::StatusOr<ontology::ChunkResult> AppendChunk(ontology::MapChunkRecord chunk,
                                                    uint32_t crc32);

  absl::StatusOr<ontology::UploadStatus> GetUpload(const std::string& session_id,
                                                   const std::string& upload_id);

  // Change detection of a committed scan against a map (`reference_map_id`, or else the
  // reference map of `area_id`). NOT_FOUND for unknown maps or an area without a reference;
  // FAILED_PRECONDITION for different frames; INVALID_ARGUMENT for bad options;
  // RESOURCE_EXHAUSTED past kMaxChangedPoints. The reference's index is kept for the next call.
  absl::StatusOr<Changes> DetectChanges(const std::string& scan_map_id,
                                        const std::string& reference_map_id,
                                        const std::string& area_id, const ChangeOptions& options);

  // OPI reports (docs/ingest.md), applied atomically: the label names the concept, the
  // points' convex hull is the shape. INVALID_ARGUMENT naming the report and field (unknown
  // label, confidence outside [0, 1], fewer than 4 points or all in one plane, numbers that are
  // not finite, a bad sensor pose); NOT_FOUND for an unknown scan; the session's errors. An
  // OPI belongs to the building of its session's robot (BuildingOfRobot), and is merged only
  // with an object of that building.
  struct OpiReport {
    std::string session_id;
    int64_t seq = 0;
    std::string label;
    float confidence = 0;
    std::string xyz;
    ontology::TimeNs observed = 0;
    ontology::Pose sensor_pose;
    std::string scan_map_id;
    std::optional<ontology::Shape> mesh;  // instead of xyz: a mesh, its shape as given
  };
  absl::StatusOr<std::vector<reasoner::KnowledgeBase::OpiOutcome>> ReportOpis(
      std::vector<OpiReport> reports);

  // A map's points, packed x, y, z (and its normals, when `normals` is given and it has them).
  absl::StatusOr<std::vector<float>> Points(const std::string& map_id,
                                            std::vector<float>* normals = nullptr);

  // The planes of a map, labelled (ingest/segment.h); with `commit`, created as entities valid
  // from the map's acquisition time (`entity_ids`, one a segment) with their relations asserted
  // (`assertion_ids`, one a relation), in the building of the robot that mapped it
  // (BuildingOfRobot). NOT_FOUND for an unknown map.
  struct SegmentResult {
    Segmentation segmentation;
    std::vector<std::string> entity_ids;
    std::vector<std::string> assertion_ids;
  };
  absl::StatusOr<SegmentResult> SegmentMap(const std::string& map_id,
                                           const SegmentOptions& options, bool commit);

 private:
  // The building of the entity whose id is `robot_id` (a mapping worker's robot): where what
  // it reports belongs. The default building ("") when there is no such entity.
  // at valid time `at` (a robot moves between buildings; its latest building when it did not
  // exist then).
  std::string BuildingOfRobot(const std::string& robot_id, ontology::TimeNs at);

  struct Reference {
    std::string map_id;
    double radius = 0;
    std::vector<float> xyz;
    std::unique_ptr<PointGrid> grid;
  };
  absl::Status CheckHeader(const ontology::MapHeader& header) const;

  ontology::Store* const store_;
  reasoner::KnowledgeBase* const kb_;
  const MapIngestOptions options_;
  absl::Mutex mutex_;
  std::shared_ptr<const Reference> reference_ ABSL_GUARDED_BY(mutex_);  // the last one used
};

}  // namespace qstrr::ingest

#endif  // QSTRR_INGEST_MAP_INGEST_H_
