// The CSV format of `qstrr pose stream`: one pose sample a line,
//   entity,time,frame,x,y,z[,qw,qx,qy,qz]
// with the time as ParseTime accepts it; blank lines and lines starting with '#' are skipped.
#ifndef QSTRR_CLIENTS_CLI_POSE_CSV_H_
#define QSTRR_CLIENTS_CLI_POSE_CSV_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "qstrr/v1/pose.pb.h"

namespace qstrr::cli {

// Parses one line into *sample and returns true; returns false for a blank or comment line.
// `now` is the time "now" stands for. Errors: InvalidArgument saying which field is wrong (the
// caller adds the file and line).
absl::StatusOr<bool> ParsePoseCsvLine(absl::string_view line, absl::Time now,
                                      qstrr::v1::PoseSample* sample);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_POSE_CSV_H_
