"""What the test servers on 127.0.0.1 share: a quiet keep-alive handler that maps request paths to files
under a root (never outside it), and serving on a free port announced through a port file."""
import http.server
import os
import socket
import urllib.parse


class StaticHandler(http.server.BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    root = "/"  # set by the server script: the realpath of the folder served

    def setup(self):
        super().setup()
        # Headers and body leave in separate writes: without this, Nagle's algorithm and the client's
        # delayed ACK would add 40 ms to every keep-alive answer.
        self.connection.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)

    def log_message(self, fmt, *a):
        pass

    def request_path(self):
        return urllib.parse.unquote(urllib.parse.urlsplit(self.path).path)

    def file_bytes(self, path):
        """The bytes of the file `path` names under the root, or None (missing, or outside the root)."""
        full = os.path.realpath(os.path.join(self.root, path.lstrip("/")))
        if not full.startswith(self.root + os.sep) or not os.path.isfile(full):
            return None
        with open(full, "rb") as f:
            return f.read()


def serve(handler, port_file):
    """Serves on 127.0.0.1 at a free port, written to `port_file` (atomically) once listening."""
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    server.daemon_threads = True
    tmp = port_file + ".tmp"
    with open(tmp, "w") as f:
        f.write(str(server.server_address[1]))
    os.rename(tmp, port_file)
    server.serve_forever()
