"""Shared pieces of the streaming tests: running the CLI, recomputing a stream report's figures from its
own per-tile records, and starting real static servers (nginx, python3 -m http.server, the fault server)
on 127.0.0.1, each stopped by the PID the test started."""
import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


class Checks:
    """Collects failed expectations so one run reports all of them."""

    def __init__(self):
        self.failures = 0

    def expect(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if not ok:
            self.failures += 1
        return ok

    def exit(self):
        print(f"{self.failures} check(s) failed" if self.failures else "all checks passed")
        sys.exit(1 if self.failures else 0)


def run(cmd, timeout=300, prefix=()):
    """Runs a command; returns (exit code, stdout, stderr). A hang is a test failure, not a stuck CI."""
    try:
        p = subprocess.run(list(prefix) + list(cmd), capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return "timeout", "", f"timed out after {timeout} s"


def close(a, b, tol=1e-6):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def check_report(c, r, label, time_limit):
    """Recomputes every total of a stream report from its per-tile records and the mesh phase."""
    t = r["texture"]
    tiles = t["tiles"]
    total = r["total"]
    c.expect(close(t["T0"], total["deadline"] - r["mesh"]["seconds"]), f"{label}: T0 = deadline - mesh time")
    c.expect(total["deadline"] <= time_limit and close(total["deadline"] + total["plannedOutputSeconds"], time_limit),
             f"{label}: the deadline leaves the planned output time ({total['plannedOutputSeconds']:.3f} s) within the limit")
    c.expect(total["seconds"] <= total["deadline"] + 1e-6, f"{label}: the transfer ended by the deadline ({total['seconds']:.3f} of {total['deadline']:.3f} s)")
    c.expect([e["order"] for e in tiles] == list(range(len(tiles))), f"{label}: tiles in transmission order")
    c.expect(all(close(e["deltaT"], e["est"] - e["act"]) for e in tiles), f"{label}: deltaT = est - act per tile (eq. 10)")
    # One request after another (a stream's steps one after another within their run): none starts before the last ended.
    c.expect(all(b["start"] >= a["start"] + a["act"] - 1e-6 for a, b in zip(tiles, tiles[1:])), f"{label}: each record starts when the one before ended")
    finish = max((e["start"] + e["act"] for e in tiles), default=0.0)
    c.expect(close(t["finish"], finish), f"{label}: finish = last tile's end")
    c.expect(close(t["Pi"], t["T0"] - finish), f"{label}: Pi = T0 - finish")
    c.expect(close(t["PiPercent"], t["Pi"] / t["T0"] * 100), f"{label}: Pi % of T0")
    ok = [e for e in tiles if "fault" not in e and not e.get("cancelled")]
    c.expect(t["bytes"] == sum(e["bytes"] for e in ok), f"{label}: bytes = sum of delivered tiles")
    best = {}
    for e in ok:
        key = (e["texture"], e["tile"])
        best[key] = max(best.get(key, 0), e["quality"])
    c.expect(t["delivered"] == len(best) and t["delivered"] + t["dropped"] + t.get("keptFallback", 0) == t["tilesInPlan"], f"{label}: delivered + dropped = tiles in plan")
    if best:
        c.expect(close(t["meanQuality"], sum(best.values()) / len(best)), f"{label}: mean quality of the delivered tiles")
        c.expect(t["minQuality"] == min(best.values()), f"{label}: minimum quality")
    faults = [e for e in tiles if "fault" in e]
    c.expect(len(t["faults"]) == len(faults), f"{label}: every fault listed ({len(faults)})")
    c.expect(close(total["surplusSeconds"], time_limit - total["seconds"]), f"{label}: total surplus = limit - transfer time")


def stream(cli, source, out_glb, report, extra=(), prefix=(), timeout=300, ok_codes=()):
    code, _, err = run([cli, "-q", "stream", source, "-o", out_glb, "--report", report, *extra], timeout=timeout, prefix=prefix)
    data = None
    if (code == 0 or code in ok_codes) and os.path.exists(report):
        with open(report) as f:
            data = json.load(f)
    return code, err.strip(), data


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, prefix=(), timeout=10):
    """Polls until something accepts on 127.0.0.1:port (inside the namespace when prefix enters one)."""
    probe = ["python3", "-c", f"import socket; socket.create_connection(('127.0.0.1', {port}), 1).close()"]
    deadline = time.time() + timeout
    while time.time() < deadline:
        if subprocess.run(list(prefix) + probe, capture_output=True).returncode == 0:
            return True
        time.sleep(0.1)
    return False


@contextlib.contextmanager
def server_process(cmd, port, prefix=()):
    """Starts a server, waits until it listens, and stops it by its PID whatever happens."""
    proc = subprocess.Popen(list(prefix) + list(cmd), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        if not wait_for_port(port, prefix):
            raise RuntimeError(f"server did not start: {' '.join(cmd)}: {proc.stderr.read().decode()[:500] if proc.poll() is not None else 'no answer'}")
        yield proc
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


@contextlib.contextmanager
def python_http_server(root, port, prefix=()):
    """`python3 -m http.server`: HTTP/1.0, no keep-alive, no Range support."""
    with server_process(["python3", "-m", "http.server", "--bind", "127.0.0.1", "--directory", root, str(port)], port, prefix) as p:
        yield p


@contextlib.contextmanager
def nginx_server(root, port, prefix=()):
    """Debian's nginx in the foreground with a private prefix: keep-alive and Range requests."""
    root = os.path.abspath(root)
    with tempfile.TemporaryDirectory(prefix="texmesh-nginx-") as d:
        conf = os.path.join(d, "nginx.conf")
        with open(conf, "w") as f:
            f.write(f"""daemon off; master_process off; worker_processes 1; pid {d}/nginx.pid; error_log {d}/error.log;
events {{ worker_connections 64; }}
http {{
  access_log off; sendfile off; keepalive_requests 100000;
  client_body_temp_path {d}/body; proxy_temp_path {d}/proxy; fastcgi_temp_path {d}/fastcgi;
  uwsgi_temp_path {d}/uwsgi; scgi_temp_path {d}/scgi;
  types {{ model/gltf+json gltf; model/gltf-binary glb; image/jpeg jpg; }}
  default_type application/octet-stream;
  server {{ listen 127.0.0.1:{port}; root {root}; }}
}}
""")
        with server_process(["nginx", "-p", d, "-e", f"{d}/error.log", "-c", conf], port, prefix) as p:
            yield p


@contextlib.contextmanager
def script_server(script, root, args=(), prefix=()):
    """One of this folder's server scripts on 127.0.0.1: yields (port, process); killed by its PID."""
    with tempfile.TemporaryDirectory(prefix="texmesh-server-") as d:
        port_file = os.path.join(d, "port")
        proc = subprocess.Popen(list(prefix) + [sys.executable, os.path.join(HERE, script), "--root", root, "--port-file", port_file, *args],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
        try:
            deadline = time.time() + 10
            while not os.path.exists(port_file) and time.time() < deadline and proc.poll() is None:
                time.sleep(0.05)
            if not os.path.exists(port_file):
                raise RuntimeError(f"{script} did not start")
            with open(port_file) as f:
                yield int(f.read()), proc
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


@contextlib.contextmanager
def fault_server(root, fault, extra=(), prefix=()):
    with script_server("fault_server.py", root, ["--fault", fault, *extra], prefix) as (port, _):
        yield port


def validate_glb(path):
    """The Khronos glTF-Validator on one file: (ok, summary)."""
    code, out, err = run(["node", os.path.join(HERE, "..", "js", "validate.mjs"), path], timeout=120)
    return code == 0, (out + err).strip().splitlines()[-1:] if (out + err).strip() else ""
