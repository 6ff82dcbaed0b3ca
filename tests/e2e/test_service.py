"""qstrrd as a service: health, reflection, clean shutdown on SIGTERM and SIGINT, restarts on the
same database, refusing a second instance on the same database, and its command line."""

import signal
import subprocess
import threading
import time

import grpc
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

import qstrr
from conftest import REPO_ROOT, free_port
from qstrr._std import (health_pb2, health_pb2_grpc, reflection_v1alpha_pb2,
                        reflection_v1alpha_pb2_grpc)

S = 1_000_000_000
T0 = 1_735_689_600 * S
SERVICES = {"qstrr.v1.OntologyService", "qstrr.v1.EntityService", "qstrr.v1.PoseService",
            "qstrr.v1.RelationService"}


def exit_code_within(server, seconds):
    """The exit code of a server that should stop by itself, or None if it is still running."""
    try:
        return server.wait(seconds)
    except subprocess.TimeoutExpired:
        return None


def test_health_serving(qstrrd):
    with grpc.insecure_channel(qstrrd.address) as channel:
        r = health_pb2_grpc.HealthStub(channel).Check(health_pb2.HealthCheckRequest(), timeout=5)
        assert r.status == health_pb2.HealthCheckResponse.SERVING


def reflect(channel, **request):
    stub = reflection_v1alpha_pb2_grpc.ServerReflectionStub(channel)
    responses = list(stub.ServerReflectionInfo(
        iter([reflection_v1alpha_pb2.ServerReflectionRequest(**request)]), timeout=10))
    assert len(responses) == 1
    r = responses[0]
    assert r.WhichOneof("message_response") != "error_response", r.error_response
    return r


def test_reflection_lists_and_describes_the_services(qstrrd):
    with grpc.insecure_channel(qstrrd.address) as channel:
        listed = {s.name for s in reflect(channel, list_services="").list_services_response.service}
        assert SERVICES <= listed, listed
        assert "grpc.health.v1.Health" in listed

        # Enough for a generic tool (grpcurl, Postman): the files of each service and of
        # everything they import, from which it calls a method it has never seen.
        pool = descriptor_pool.DescriptorPool()
        files = {}
        for service in sorted(SERVICES):
            r = reflect(channel, file_containing_symbol=service)
            for raw in r.file_descriptor_response.file_descriptor_proto:
                fd = descriptor_pb2.FileDescriptorProto.FromString(raw)
                files[fd.name] = fd
        pending = dict(files)
        while pending:  # add in dependency order
            ready = [n for n, fd in pending.items() if all(
                d not in pending for d in fd.dependency)]
            assert ready, f"unresolvable imports among {sorted(pending)}"
            for n in ready:
                pool.Add(pending.pop(n))
        svc = pool.FindServiceByName("qstrr.v1.OntologyService")
        methods = {m.name for m in svc.methods}
        assert {"GetOntology", "IsA", "ExtendOntology"} <= methods
        assert {m.name for m in pool.FindServiceByName("qstrr.v1.PoseService").methods} >= {
            "AppendPoses", "StreamPoses", "GetPose", "ListPoses"}

        is_a = svc.FindMethodByName("IsA")
        factory = message_factory.MessageFactory(pool)
        req_cls = factory.GetPrototype(is_a.input_type)
        resp_cls = factory.GetPrototype(is_a.output_type)
        call = channel.unary_unary("/qstrr.v1.OntologyService/IsA",
                                   request_serializer=req_cls.SerializeToString,
                                   response_deserializer=resp_cls.FromString)
        assert call(req_cls(concept_name="Chair", ancestor="Furniture"), timeout=5).is_a


def populate(kb):
    kb.add_concept("Gizmo", "Device")
    kb.create_entity("Gizmo", id="g1", label="first", shape=qstrr.box((0, 0, 0), (1, 1, 1)),
                     mass=2.0, valid_time=T0)
    kb.update_entity("g1", label="second")
    kb.create_entity("Room", id="room", valid_time=T0)
    kb.append_poses([qstrr.PoseSample("g1", T0 + i * S, (i, 0, 0)) for i in range(5)])
    kb.assert_relation("g1", "NTPP", "room", begin=T0, id="in")
    kb.assert_relation("g1", "EC", "room", begin=T0, id="touch")
    kb.retract_relation("touch")


def everything(kb):
    """What populate wrote, as readable state (comparable across restarts)."""
    return (kb.export_ontology().text, kb.ontology().version,
            [(e.id, e.label, e.shape, e.attributes, e.record_time.ns)
             for e in kb.list_entities()],
            [(h.label, h.record_time.ns, h.deleted) for h in kb.entity_history("g1")],
            [(s.time.ns, s.position, s.record_time.ns) for s in kb.poses("g1")],
            [(r.id, r.relation, r.retracted_at and r.retracted_at.ns)
             for r in kb.relations(include_retracted=True)])


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_signal_exits_0_and_the_data_is_there_after_restart(qstrrd, sig):
    with qstrr.Client(qstrrd.address) as kb:
        populate(kb)
        before = everything(kb)
    assert before[1] == 1 and len(before[2]) == 2 and len(before[4]) == 5
    assert qstrrd.terminate(sig) == 0, qstrrd.log_tail()
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        assert everything(kb) == before
        # And it goes on from there.
        kb.append_poses([qstrr.PoseSample("g1", T0 + 5 * S, (5, 0, 0))])
        assert kb.add_concept("Gadget", "Device").version == 2
    assert qstrrd.terminate() == 0


def test_restart_twice_after_sigkill(qstrrd):
    with qstrr.Client(qstrrd.address) as kb:
        populate(kb)
        before = everything(kb)
    qstrrd.kill()
    qstrrd.restart()
    qstrrd.kill()
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        assert everything(kb) == before


def test_sigterm_finishes_a_stream_in_flight(qstrrd):
    with qstrr.Client(qstrrd.address) as kb:
        kb.create_entity("Robot", id="r", valid_time=T0)
        acked, errors = [], []
        stop = threading.Event()

        def batches():
            for b in range(100_000):
                if stop.is_set():
                    return
                yield [qstrr.PoseSample("r", T0 + (b * 10 + i) * 1000, (b, i, 0))
                       for i in range(10)]

        def run():
            try:
                for a in kb.stream_poses(batches()):
                    acked.append(a.batch_id)
            except qstrr.QstrrError as e:
                errors.append(e)

        t = threading.Thread(target=run)
        t.start()
        deadline = time.monotonic() + 20
        while len(acked) < 20 and time.monotonic() < deadline and t.is_alive():
            time.sleep(0.01)
        assert len(acked) >= 20, (errors, qstrrd.log_tail())
        rc = qstrrd.terminate(timeout=30)
        stop.set()
        t.join(30)
        assert not t.is_alive()
        assert rc == 0, qstrrd.log_tail()
        n = len(acked)
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        stored = [s.time.ns for s in kb.poses("r")]
    # Every acknowledged batch is there; what is there is the batches in the order sent, whole.
    assert len(stored) >= n * 10
    assert stored == [T0 + j * 1000 for j in range(len(stored))]
    assert len(stored) % 10 == 0


def test_second_qstrrd_on_the_same_db_refuses_to_start(qstrrd, qstrrd_factory):
    with qstrr.Client(qstrrd.address) as kb:
        populate(kb)
        before = everything(kb)
    second = qstrrd_factory(db_path=qstrrd.db_path, start=False)
    second.port = free_port()
    second.spawn()
    rc = exit_code_within(second, 15)
    if rc is None:
        serving = "unknown"
        try:
            with qstrr.Client(second.address, timeout=2) as other:
                serving = other.health()
        except qstrr.QstrrError as e:
            serving = e.code.name
        pytest.fail(f"a second qstrrd on {qstrrd.db_path} is still running after 15 s "
                    f"(health: {serving}):\n{second.log_tail()}")
    assert rc != 0
    log = second.log_text()
    assert log.strip(), "no message"
    assert str(qstrrd.db_path) in log or any(
        w in log.lower() for w in ("lock", "in use", "another", "already")), log
    # The first is unharmed and keeps serving, reads and writes.
    assert qstrrd.running
    with qstrr.Client(qstrrd.address) as kb:
        assert kb.health() == "SERVING"
        assert everything(kb) == before
        kb.create_entity("Chair", id="after-refusal")
    assert qstrrd.terminate() == 0
    qstrrd.restart()
    with qstrr.Client(qstrrd.address) as kb:
        assert kb.get_entity("after-refusal").concept == "Chair"


def test_second_qstrrd_on_the_same_port_refuses_to_start(qstrrd, qstrrd_factory, tmp_path):
    other = qstrrd_factory(db_path=tmp_path / "other.db", start=False)
    other.port = qstrrd.port
    other.spawn()
    rc = exit_code_within(other, 15)
    if rc is None:
        pytest.fail(f"a second qstrrd listens on {qstrrd.address} too (SO_REUSEPORT?): "
                    f"clients would reach either database:\n{other.log_tail()}")
    assert rc != 0
    assert any(w in other.log_text().lower() for w in ("address", "port", "listen", "bind"))
    with qstrr.Client(qstrrd.address) as kb:
        assert kb.health() == "SERVING"


def test_custom_ontology_file(qstrrd_factory, tmp_path):
    path = tmp_path / "site.qont"
    path.write_text((REPO_ROOT / "ontology" / "default.qont").read_text()
                    + '\nconcept ForkliftRobot is_a=Robot doc="A robot that lifts pallets."\n')
    server = qstrrd_factory(args=["--ontology", str(path)])
    with qstrr.Client(server.address) as kb:
        assert kb.is_a("ForkliftRobot", "PhysicalObject")
        assert kb.ontology().version == 0
        kb.create_entity("ForkliftRobot", id="f1")


def test_bad_ontology_file_is_refused_naming_file_and_line(qstrrd_factory, tmp_path):
    path = tmp_path / "broken.qont"
    lines = (REPO_ROOT / "ontology" / "default.qont").read_text().splitlines()
    lines.append("concept Widget is_a=Gadget")
    path.write_text("\n".join(lines) + "\n")
    server = qstrrd_factory(args=["--ontology", str(path)], start=False)
    server.port = free_port()
    server.spawn()
    rc = exit_code_within(server, 15)
    if rc is None:
        pytest.fail(f"qstrrd started with a broken ontology:\n{server.log_tail()}")
    assert rc != 0
    log = server.log_text()
    assert f"broken.qont:{len(lines)}" in log, log
    assert "Gadget" in log


def test_unknown_flag_is_refused(qstrrd_bin, tmp_path):
    r = subprocess.run([str(qstrrd_bin), "--no-such-flag", "--db", str(tmp_path / "x.db")],
                       capture_output=True, text=True, timeout=15)
    assert r.returncode != 0
    assert "no-such-flag" in r.stdout + r.stderr
