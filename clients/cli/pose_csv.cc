#include "clients/cli/pose_csv.h"

#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "clients/cli/values.h"

namespace qstrr::cli {

absl::StatusOr<bool> ParsePoseCsvLine(absl::string_view line, absl::Time now,
                                      qstrr::v1::PoseSample* sample) {
  absl::string_view trimmed = absl::StripAsciiWhitespace(line);
  if (trimmed.empty() || trimmed[0] == '#') return false;
  std::vector<std::string> fields = SplitTrimmed(trimmed, ',');
  if (fields.size() != 10 && fields.size() != 6) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected 10 fields entity,time,frame,x,y,z,qw,qx,qy,qz (or 6, without the "
                     "orientation), got ",
                     fields.size()));
  }
  sample->Clear();
  if (fields[0].empty()) return absl::InvalidArgumentError("field 1 (entity) is empty");
  sample->set_entity_id(fields[0]);
  absl::StatusOr<absl::Time> t = ParseTime(fields[1], now);
  absl::StatusOr<google::protobuf::Timestamp> ts =
      t.ok() ? ToTimestamp(*t) : absl::StatusOr<google::protobuf::Timestamp>(t.status());
  if (!ts.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("field 2 (time): ", ts.status().message()));
  }
  *sample->mutable_valid_time() = *ts;
  if (fields[2].empty()) return absl::InvalidArgumentError("field 3 (frame) is empty");
  sample->set_frame_id(fields[2]);
  static const char* const kNames[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  double v[7];
  for (size_t i = 3; i < fields.size(); ++i) {
    absl::StatusOr<double> d = ParseDouble(fields[i]);
    if (!d.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("field ", i + 1, " (", kNames[i - 3], "): ", d.status().message()));
    }
    v[i - 3] = *d;
  }
  auto* p = sample->mutable_pose()->mutable_position();
  p->set_x(v[0]);
  p->set_y(v[1]);
  p->set_z(v[2]);
  if (fields.size() == 10) {
    auto* q = sample->mutable_pose()->mutable_orientation();
    q->set_w(v[3]);
    q->set_x(v[4]);
    q->set_y(v[5]);
    q->set_z(v[6]);
  }
  return true;
}

}  // namespace qstrr::cli
