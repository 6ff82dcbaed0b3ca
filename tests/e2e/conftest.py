"""End-to-end fixtures: a real qstrrd on a free loopback port with its own SQLite file.

The build under test is $QSTRR_BUILD_DIR (default: <repo>/build): the programs
$QSTRR_BUILD_DIR/bin/qstrrd and $QSTRR_BUILD_DIR/bin/qstrr, and the Python client in
$QSTRR_BUILD_DIR/python (put on sys.path and PYTHONPATH here). Nothing is skipped: a missing
program or package fails with a message that says how to build it.

    QSTRR_BUILD_DIR=build /usr/bin/python3 -m pytest tests/e2e

Fixtures:
- ``qstrrd``: a started server (a :class:`Qstrrd`) with ``.address``, ``.db_path``, ``.kill()``
  (SIGKILL), ``.terminate()`` (SIGTERM, returns the exit code), ``.restart()`` (same db), and
  ``.log_text()``; stopped at the end of the test.
- ``qstrrd_factory``: ``qstrrd_factory(db_path=None, start=True, args=())`` makes more servers.
- ``kb``: a qstrr.Client connected to ``qstrrd``.
- ``qstrrd_bin``, ``qstrr_bin``: the paths of the two programs (failing if missing).
"""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
BUILD_DIR = Path(os.environ.get("QSTRR_BUILD_DIR") or REPO_ROOT / "build").resolve()
PYTHON_DIR = BUILD_DIR / "python"
QSTRRD_BIN = BUILD_DIR / "bin" / "qstrrd"
QSTRR_BIN = BUILD_DIR / "bin" / "qstrr"

START_TIMEOUT_S = 30.0
STOP_TIMEOUT_S = 20.0

sys.path.insert(0, str(PYTHON_DIR))
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(PYTHON_DIR)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])


def _build_hint(target):
    return (f"build it with `cmake --build {BUILD_DIR} --target {target}`, or point "
            f"QSTRR_BUILD_DIR at the build directory (now {BUILD_DIR})")


def pytest_configure(config):
    if not (PYTHON_DIR / "qstrr" / "__init__.py").is_file() or not (
            PYTHON_DIR / "qstrr" / "_std" / "health_pb2_grpc.py").is_file():
        raise pytest.UsageError(
            f"the Python client is not in {PYTHON_DIR}: {_build_hint('qstrr_python')}")


def require_program(path, target):
    if not path.is_file() or not os.access(path, os.X_OK):
        pytest.fail(f"{path} is missing or not executable: {_build_hint(target)}", pytrace=False)
    return path


def free_port():
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class StartError(AssertionError):
    pass


class Qstrrd:
    """One qstrrd process on a loopback port with a given database file.

    restart() reuses the port when it can (so open clients reconnect), else takes a new one and
    updates ``.address``. Logs (stdout and stderr) go to ``<log_dir>/qstrrd-<n>.log``.
    """

    def __init__(self, db_path, log_dir, args=(), binary=None):
        self.binary = Path(binary or QSTRRD_BIN)
        self.db_path = Path(db_path)
        self.log_dir = Path(log_dir)
        self.args = list(args)
        self.port = None
        self.process = None
        self.returncode = None
        self.starts = 0
        self.log_path = None

    @property
    def address(self):
        return f"127.0.0.1:{self.port}"

    @property
    def running(self):
        return self.process is not None and self.process.poll() is None

    @property
    def pid(self):
        return self.process.pid if self.process else None

    def command(self):
        return [str(self.binary), "--listen", self.address, "--db", str(self.db_path), *self.args]

    def spawn(self):
        """Starts the process without waiting for it to serve."""
        assert not self.running, "qstrrd is already running"
        self.starts += 1
        self.log_path = self.log_dir / f"qstrrd-{self.starts}.log"
        log = open(self.log_path, "wb")
        try:
            self.process = subprocess.Popen(self.command(), stdout=log, stderr=subprocess.STDOUT,
                                            stdin=subprocess.DEVNULL, cwd=self.log_dir)
        finally:
            log.close()
        self.returncode = None
        return self.process

    def start(self, timeout=START_TIMEOUT_S):
        """Starts qstrrd and waits until its health service says SERVING. Retries on another
        port when the port was taken in the meantime."""
        require_program(self.binary, "qstrrd")
        if self.port is None:
            self.port = free_port()
        for attempt in range(3):
            self.spawn()
            try:
                self.wait_serving(timeout)
                return self
            except StartError:
                log = self.log_text().lower()
                port_taken = any(w in log for w in ("address", "bind", "port"))
                if self.running or not port_taken or attempt == 2:
                    self.stop()
                    raise
                self.port = free_port()

    def wait_serving(self, timeout=START_TIMEOUT_S):
        import grpc
        from qstrr._std import health_pb2, health_pb2_grpc

        deadline = time.monotonic() + timeout
        last = "no answer"
        # A fresh channel (and subchannel) per attempt: a connection attempt made while qstrrd
        # was starting can hang for seconds in gRPC's handshake, and a shared one would wait
        # for it.
        options = [("grpc.use_local_subchannel_pool", 1)]
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                self.returncode = self.process.returncode
                raise StartError(f"qstrrd exited with {self.returncode} before serving:\n"
                                 f"{self.log_tail()}")
            with grpc.insecure_channel(self.address, options=options) as channel:
                try:
                    r = health_pb2_grpc.HealthStub(channel).Check(
                        health_pb2.HealthCheckRequest(), timeout=0.25)
                    if r.status == health_pb2.HealthCheckResponse.SERVING:
                        return
                    last = health_pb2.HealthCheckResponse.ServingStatus.Name(r.status)
                except grpc.RpcError as e:
                    last = f"{e.code().name}: {e.details()}"
            time.sleep(0.02)
        raise StartError(f"qstrrd at {self.address} not SERVING after {timeout}s "
                         f"(last: {last}):\n{self.log_tail()}")

    def kill(self):
        """SIGKILL: the process dies at once, in whatever it was doing."""
        if self.running:
            self.process.send_signal(signal.SIGKILL)
        return self.wait(STOP_TIMEOUT_S)

    def terminate(self, sig=signal.SIGTERM, timeout=STOP_TIMEOUT_S):
        """Sends SIGTERM (or ``sig``) and returns the exit code. Fails (after a SIGKILL) when
        the process has not exited within ``timeout`` seconds."""
        if self.process is None:
            raise AssertionError("qstrrd was never started")
        if self.running:
            self.process.send_signal(sig)
        try:
            return self.wait(timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            raise AssertionError(f"qstrrd did not exit within {timeout}s of "
                                 f"{signal.Signals(sig).name}:\n{self.log_tail()}") from None

    def wait(self, timeout):
        if self.process is None:
            return None
        self.returncode = self.process.wait(timeout)
        return self.returncode

    def restart(self, timeout=START_TIMEOUT_S):
        """Starts qstrrd again on the same database (stopping it cleanly first if running)."""
        if self.running:
            self.terminate()
        return self.start(timeout)

    def stop(self):
        """Teardown: SIGTERM, and SIGKILL when that does not work. Returns the exit code."""
        if not self.running:
            return self.returncode
        try:
            return self.terminate()
        except AssertionError:
            return self.returncode

    def log_text(self):
        if self.log_path is None or not self.log_path.exists():
            return ""
        return self.log_path.read_text(errors="replace")

    def log_tail(self, lines=40):
        text = self.log_text().splitlines()
        return "\n".join(f"  | {l}" for l in text[-lines:]) or "  | (no output)"

    def __repr__(self):
        return f"Qstrrd({self.address}, db={self.db_path}, pid={self.pid})"


@pytest.hookimpl(hookwrapper=True, tryfirst=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    setattr(item, f"rep_{rep.when}", rep)


def _print_logs_on_failure(request, servers):
    rep = getattr(request.node, "rep_call", None)
    if rep is not None and rep.failed:
        for s in servers:
            print(f"--- log of {s!r} ({s.log_path}):\n{s.log_tail(80)}")


@pytest.fixture
def qstrrd_bin():
    return require_program(QSTRRD_BIN, "qstrrd")


@pytest.fixture
def qstrr_bin():
    return require_program(QSTRR_BIN, "qstrr")


@pytest.fixture
def qstrrd_factory(tmp_path, request):
    """Makes qstrrd processes: factory(db_path=None, start=True, args=()). Each gets its own
    log directory; db_path defaults to a new file in tmp_path."""
    servers = []

    def make(db_path=None, start=True, args=()):
        n = len(servers) + 1
        log_dir = tmp_path / f"qstrrd{n}"
        log_dir.mkdir()
        server = Qstrrd(db_path or tmp_path / f"qstrr{n}.db", log_dir, args)
        servers.append(server)
        if start:
            server.start()
        return server

    yield make
    _print_logs_on_failure(request, servers)
    for s in servers:
        s.stop()


@pytest.fixture
def qstrrd(qstrrd_factory, qstrrd_bin):
    """A running qstrrd with a fresh database and the default ontology."""
    return qstrrd_factory()


@pytest.fixture
def kb(qstrrd):
    import qstrr

    with qstrr.Client(qstrrd.address) as client:
        yield client


@pytest.fixture(scope="module")
def module_qstrrd(tmp_path_factory):
    """One qstrrd shared by the tests of a module (for tests that only read, or that check
    that nothing changed)."""
    require_program(QSTRRD_BIN, "qstrrd")
    d = tmp_path_factory.mktemp("qstrrd")
    server = Qstrrd(d / "qstrr.db", d)
    server.start()
    yield server
    server.stop()
