"""The documented limits (docs/api.md, "Limits") against a real qstrrd: oversized strings are
INVALID_ARGUMENT with a bounded message, oversized shapes RESOURCE_EXHAUSTED naming the count and
the limit, page tokens authenticated, paths bounded."""

import grpc
import pytest

import qstrr
from qstrr.v1 import entity_pb2, ontology_pb2, pose_pb2, shape_pb2

C = grpc.StatusCode
S = 1_000_000_000
T0 = 1_797_033_600 * S  # 2026-12-12T00:00:00Z


def call_error(fn, request):
    with pytest.raises(grpc.RpcError) as e:
        fn(request, timeout=30)
    return e.value


def create(concept="Chair", id="", label="", shape=None):
    r = entity_pb2.CreateEntityRequest()
    r.entity.concept_name = concept
    r.entity.id = id
    r.entity.label = label
    if shape is not None:
        r.entity.shape.CopyFrom(shape)
    return r


# Before the limits, a 20,000-character concept name was echoed whole ("unknown concept '...'"),
# and past ~16 KB the client got RESOURCE_EXHAUSTED for the status metadata instead.
@pytest.mark.parametrize("request_of, field, limit", [
    (lambda s: create(concept=s), "entity.concept_name", 256),
    (lambda s: create(id=s), "entity.id", 128),
    (lambda s: create(label=s), "entity.label", 1024),
    (lambda s: entity_pb2.GetEntityRequest(id=s), "id", 128),
])
@pytest.mark.parametrize("length", [20_000, 100_000])
def test_oversized_strings_are_invalid_argument_with_a_bounded_message(kb, request_of, field,
                                                                        limit, length):
    rpc = kb.entity_stub.GetEntity if field == "id" else kb.entity_stub.CreateEntity
    e = call_error(rpc, request_of("Q" * length))
    assert e.code() == C.INVALID_ARGUMENT, e
    assert e.details().startswith(f"{field}: {length} bytes, at most {limit} ('QQQQ"), e.details()
    assert e.details().endswith(f"...' ({length} bytes))"), e.details()
    assert len(e.details()) < 200


def test_strings_at_their_limit_pass_the_check(kb):
    created = kb.entity_stub.CreateEntity(create(id="c" * 128, label="l" * 1024), timeout=30)
    assert created.label == "l" * 1024
    e = call_error(kb.entity_stub.CreateEntity, create(concept="K" * 256))
    assert e.code() == C.INVALID_ARGUMENT and "unknown concept" in e.details(), e.details()


def test_an_ontology_extension_with_a_long_doc_is_refused(kb):
    r = ontology_pb2.ExtendOntologyRequest()
    r.concept_def.name = "Stool"
    r.concept_def.parents.append("Furniture")
    r.concept_def.doc = "d" * 4097
    e = call_error(kb.ontology_stub.ExtendOntology, r)
    assert e.code() == C.INVALID_ARGUMENT
    assert e.details().startswith("concept_def.doc: 4097 bytes, at most 4096"), e.details()


def cube_mesh():
    v = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    t = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
         (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return qstrr.mesh(v, t)


def test_too_many_triangles_or_points_is_resource_exhausted(qstrrd_factory):
    server = qstrrd_factory(args=["--max_shape_triangles", "11", "--max_shape_points", "7"])
    with qstrr.Client(server.address) as kb:
        e = call_error(kb.entity_stub.CreateEntity, create(shape=cube_mesh()))
        assert e.code() == C.RESOURCE_EXHAUSTED
        # 8 points are counted first.
        assert e.details() == ("entity.shape.mesh: 8 points; at most 7 "
                               "(qstrrd --max_shape_points)"), e.details()
    server.terminate()
    server.args = ["--max_shape_triangles", "11"]
    server.start()
    with qstrr.Client(server.address) as kb:
        e = call_error(kb.entity_stub.CreateEntity, create(shape=cube_mesh()))
        assert e.code() == C.RESOURCE_EXHAUSTED
        assert e.details() == ("entity.shape.mesh: 12 triangles; at most 11 "
                               "(qstrrd --max_shape_triangles)"), e.details()
        hull = shape_pb2.Shape()
        hull.convex_hull.points.extend([0.0] * 3 * 8)
        up = entity_pb2.UpdateEntityRequest(entity=create(shape=hull).entity)
        up.entity.id = "x"
        hull.convex_hull.points.extend([0.0] * 3 * 1_000_000)
        up.entity.shape.CopyFrom(hull)
        e = call_error(kb.entity_stub.UpdateEntity, up)
        assert e.code() == C.RESOURCE_EXHAUSTED and "1000008 points" in e.details(), e.details()
    server.terminate()
    server.args = ["--max_shape_triangles", "12"]
    server.start()
    with qstrr.Client(server.address) as kb:
        assert kb.entity_stub.CreateEntity(create(shape=cube_mesh()), timeout=30).id


def test_page_tokens_are_authenticated(qstrrd_factory):
    server = qstrrd_factory()
    other = qstrrd_factory()
    with qstrr.Client(server.address) as kb, qstrr.Client(other.address) as kb2:
        for i in range(3):
            kb.create_entity("Chair", id=f"chair-{i}")
            kb2.create_entity("Chair", id=f"chair-{i}")
        page = kb.entity_stub.ListEntities(entity_pb2.ListEntitiesRequest(page_size=1), timeout=30)
        token = page.next_page_token
        assert token
        following = kb.entity_stub.ListEntities(
            entity_pb2.ListEntitiesRequest(page_size=1, page_token=token), timeout=30)
        assert [e.id for e in following.entities] == ["chair-1"]
        # Each character edited: refused, never read as another cursor.
        for i in range(len(token)):
            edited = token[:i] + ("A" if token[i] != "A" else "B") + token[i + 1:]
            e = call_error(kb.entity_stub.ListEntities,
                           entity_pb2.ListEntitiesRequest(page_size=1, page_token=edited))
            assert e.code() == C.INVALID_ARGUMENT, (i, edited)
            assert e.details() == "page_token: not a token this server issued", e.details()
        # Another server's (another store's) token is foreign.
        e = call_error(kb2.entity_stub.ListEntities,
                       entity_pb2.ListEntitiesRequest(page_size=1, page_token=token))
        assert e.code() == C.INVALID_ARGUMENT and "not a token this server issued" in e.details()
        # A token of another listing is refused too.
        e = call_error(kb.pose_stub.ListPoses,
                       pose_pb2.ListPosesRequest(entity_id="chair-0", page_token=token))
        assert e.code() == C.INVALID_ARGUMENT and "page_token" in e.details()
    # The key is kept in the store: a token outlives a restart.
    server.restart()
    with qstrr.Client(server.address) as kb:
        again = kb.entity_stub.ListEntities(
            entity_pb2.ListEntitiesRequest(page_size=1, page_token=token), timeout=30)
        assert [e.id for e in again.entities] == ["chair-1"]


def test_a_path_past_the_latest_time_is_refused(kb):
    kb.create_entity("Robot", id="slow", valid_time=T0 - S)
    r = pose_pb2.AppendPathRequest(entity_id="slow", frame_id="map", speed=1e-9)
    r.start.seconds = T0 // S
    r.waypoints.add().position.x = 0
    r.waypoints.add().position.x = 1e9
    for w in r.waypoints:
        w.orientation.w = 1
    e = call_error(kb.pose_stub.AppendPath, r)
    assert e.code() == C.INVALID_ARGUMENT
    assert "waypoint 1 is reached" in e.details() and "2262" in e.details(), e.details()
