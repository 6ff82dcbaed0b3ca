// qstrr coverage area: the floor coverage (EventService.GetFloorCoverage) as tables in the
// terminal and as an SVG floor plan: the floor, what each camera sees of it, the blind areas,
// the obstacles and the cameras.
#ifndef QSTRR_CLIENTS_CLI_FLOOR_PLAN_H_
#define QSTRR_CLIENTS_CLI_FLOOR_PLAN_H_

#include <ostream>
#include <string>

#include "qstrr/v1/event.pb.h"

namespace qstrr::cli {

// "floor coverage of garage at 1 m above its floor (z = 1.000), at recognition".
std::string FloorTitle(const qstrr::v1::GetFloorCoverageRequest& req,
                       const qstrr::v1::GetFloorCoverageResponse& resp);

// The summary, then one table per camera, room and set of cameras.
void PrintFloorCoverage(const qstrr::v1::GetFloorCoverageRequest& req,
                        const qstrr::v1::GetFloorCoverageResponse& resp, std::ostream& out);

// The plan as a standalone SVG document (north up: y grows upwards in the plan).
std::string FloorPlanSvg(const qstrr::v1::GetFloorCoverageRequest& req,
                         const qstrr::v1::GetFloorCoverageResponse& resp);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_FLOOR_PLAN_H_
