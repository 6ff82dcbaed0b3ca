// Reading an IFC file (STEP physical file, IFC2X3 or IFC4) into an IfcModel with IFC++, which
// parses both schemas into its IFC4 classes and triangulates the bodies with its bundled Carve.
#ifndef QSTRR_BIM_READ_IFC_H_
#define QSTRR_BIM_READ_IFC_H_

#include <string>

#include "absl/status/statusor.h"
#include "bim/ifc_model.h"

namespace qstrr::bim {

// Reads the IFC file at `path`: the spatial structure, the spaces, walls, slabs, roofs, doors,
// windows, stairs, columns, beams, furnishing elements and openings with their meshes in the
// building frame (metres), and the containment, aggregation, voids, fills and space-boundary
// relations.
//
// Errors: NOT_FOUND when the file does not exist; INVALID_ARGUMENT when it can not be read, is no
// STEP file (no "ISO-10303-21;" header), has no DATA section, or IFC++ read no entity from it
// (the message then quotes IFC++'s first errors); FAILED_PRECONDITION when it has no IfcBuilding.
// An element whose geometry IFC++ can not triangulate is kept with IfcShell::kNone and the
// message in `geometry_error`: one bad element does not fail the file.
//
// Never throws: whatever IFC++ or Carve throws becomes an INTERNAL status naming the file. Not
// for concurrent calls from several threads (IFC++ and Carve keep global state, such as Carve's
// epsilon, and its parser sets the C library's LC_NUMERIC to "C" while it parses). Needs no
// installed locale.
absl::StatusOr<IfcModel> ReadIfc(const std::string& path);

}  // namespace qstrr::bim

#endif  // QSTRR_BIM_READ_IFC_H_
