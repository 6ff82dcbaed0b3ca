#include "server/request_limits.h"

#include <string>

#include "absl/strings/match.h"
#include "gtest/gtest.h"
#include "ontology/limits.h"
#include "qstrr/v1/entity.pb.h"
#include "qstrr/v1/ingest.pb.h"
#include "qstrr/v1/ontology.pb.h"

namespace qstrr::server {
namespace {

TEST(MaxStringLengthTest, ByFieldName) {
  EXPECT_EQ(MaxStringLength("id"), ontology::kMaxIdLength);
  EXPECT_EQ(MaxStringLength("entity_id"), ontology::kMaxIdLength);
  EXPECT_EQ(MaxStringLength("range_space_ids"), ontology::kMaxIdLength);
  EXPECT_EQ(MaxStringLength("frame_id"), ontology::kMaxNameLength);
  EXPECT_EQ(MaxStringLength("concept_name"), ontology::kMaxNameLength);
  EXPECT_EQ(MaxStringLength("label"), ontology::kMaxLabelLength);
  EXPECT_EQ(MaxStringLength("doc"), ontology::kMaxDocLength);
  EXPECT_EQ(MaxStringLength("text"), ontology::kMaxOntologyTextLength);
}

TEST(CheckStringLimitsTest, OneByteEitherSideOfTheLimit) {
  v1::CreateEntityRequest r;
  r.mutable_entity()->set_concept_name(std::string(ontology::kMaxNameLength, 'C'));
  r.mutable_entity()->set_label(std::string(ontology::kMaxLabelLength, 'l'));
  EXPECT_TRUE(CheckStringLimits(r).ok());
  r.mutable_entity()->set_concept_name(std::string(ontology::kMaxNameLength + 1, 'C'));
  const absl::Status s = CheckStringLimits(r);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message().substr(0, 46), "entity.concept_name: 257 bytes, at most 256 ('");
  EXPECT_LT(s.message().size(), 200u);
}

TEST(CheckStringLimitsTest, NamesRepeatedAndNestedFieldsByPath) {
  v1::ReportOpisRequest r;
  r.add_reports()->set_label("chair");
  r.add_reports()->set_label(std::string(20'000'000, 'x'));
  const absl::Status s = CheckStringLimits(r);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message().substr(0, 44), "reports[1].label: 20000000 bytes, at most 10");
  EXPECT_LT(s.message().size(), 200u);

  v1::ExtendOntologyRequest e;
  e.mutable_concept_def()->add_parents("Furniture");
  e.mutable_concept_def()->add_parents(std::string(300, 'P'));
  EXPECT_TRUE(absl::StartsWith(CheckStringLimits(e).message(),
                               "concept_def.parents[1]: 300 bytes, at most 256"));
}

TEST(CheckStringLimitsTest, BytesAreNotStrings) {
  v1::ReportOpisRequest r;
  r.add_reports()->set_xyz(std::string(100'000, '\0'));
  EXPECT_TRUE(CheckStringLimits(r).ok());
}

TEST(CheckShapeSizeTest, CountsPointsAndTriangles) {
  const ShapeLimits limits{.max_points = 4, .max_triangles = 2};
  v1::Shape mesh;
  for (int i = 0; i < 12; ++i) mesh.mutable_mesh()->add_vertices_f64(i);
  for (int i = 0; i < 6; ++i) mesh.mutable_mesh()->add_indices(i % 4);
  EXPECT_TRUE(CheckShapeSize(mesh, limits, "entity.shape").ok());
  mesh.mutable_mesh()->add_indices(0);
  mesh.mutable_mesh()->add_indices(1);
  mesh.mutable_mesh()->add_indices(2);
  absl::Status s = CheckShapeSize(mesh, limits, "entity.shape");
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(s.message(),
            "entity.shape.mesh: 3 triangles; at most 2 (qstrrd --max_shape_triangles)");
  for (int i = 0; i < 3; ++i) mesh.mutable_mesh()->add_vertices_f64(i);
  EXPECT_EQ(CheckShapeSize(mesh, limits, "entity.shape").message(),
            "entity.shape.mesh: 5 points; at most 4 (qstrrd --max_shape_points)");

  v1::Shape hull;
  for (int i = 0; i < 15; ++i) hull.mutable_convex_hull()->add_points(i);
  EXPECT_EQ(CheckShapeSize(hull, limits, "x").code(), absl::StatusCode::kResourceExhausted);
  v1::Shape box;
  box.mutable_box();
  EXPECT_TRUE(CheckShapeSize(box, limits, "x").ok());
}

}  // namespace
}  // namespace qstrr::server
