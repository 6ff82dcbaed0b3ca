// OntologyService: reads and extensions of the ontology.
#ifndef QSTRR_SERVER_ONTOLOGY_SERVICE_H_
#define QSTRR_SERVER_ONTOLOGY_SERVICE_H_

#include "qstrr/v1/ontology.grpc.pb.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::server {

class OntologyService final : public v1::OntologyService::Service {
 public:
  // `kb` is borrowed and outlives the service.
  explicit OntologyService(reasoner::KnowledgeBase* kb) : kb_(kb) {}

  grpc::Status GetOntology(grpc::ServerContext*, const v1::GetOntologyRequest*,
                           v1::Ontology*) override;
  grpc::Status ExportOntology(grpc::ServerContext*, const v1::ExportOntologyRequest*,
                              v1::ExportOntologyResponse*) override;
  grpc::Status GetConcept(grpc::ServerContext*, const v1::GetConceptRequest*,
                          v1::Concept*) override;
  grpc::Status ListConcepts(grpc::ServerContext*, const v1::ListConceptsRequest*,
                            v1::ListConceptsResponse*) override;
  grpc::Status IsA(grpc::ServerContext*, const v1::IsARequest*, v1::IsAResponse*) override;
  grpc::Status GetRelationType(grpc::ServerContext*, const v1::GetRelationTypeRequest*,
                               v1::RelationType*) override;
  grpc::Status ListRelationTypes(grpc::ServerContext*, const v1::ListRelationTypesRequest*,
                                 v1::ListRelationTypesResponse*) override;
  grpc::Status ListEventTypes(grpc::ServerContext*, const v1::ListEventTypesRequest*,
                              v1::ListEventTypesResponse*) override;
  grpc::Status ExtendOntology(grpc::ServerContext*, const v1::ExtendOntologyRequest*,
                              v1::ExtendOntologyResponse*) override;

 private:
  reasoner::KnowledgeBase* const kb_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_ONTOLOGY_SERVICE_H_
