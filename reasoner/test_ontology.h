// For reasoner/ tests (and benchmarks): the default ontology file, built. The target defines
// QSTRR_DEFAULT_ONTOLOGY as the file's path (reasoner/CMakeLists.txt).
#ifndef QSTRR_REASONER_TEST_ONTOLOGY_H_
#define QSTRR_REASONER_TEST_ONTOLOGY_H_

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "ontology/ontology.h"
#include "ontology/ontology_format.h"

namespace qstrr::reasoner {

// Aborts with the error when the file does not build (a broken checkout, not a test failure).
inline ontology::Ontology DefaultOntologyForTests() {
  auto defs = ontology::ReadOntologyFile(QSTRR_DEFAULT_ONTOLOGY);
  if (!defs.ok()) {
    std::fprintf(stderr, "%s\n", std::string(defs.status().message()).c_str());
    std::abort();
  }
  auto o = ontology::Ontology::Build(*std::move(defs));
  if (!o.ok()) {
    std::fprintf(stderr, "%s\n", std::string(o.status().message()).c_str());
    std::abort();
  }
  return *std::move(o);
}

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_TEST_ONTOLOGY_H_
