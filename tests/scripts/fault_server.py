#!/usr/bin/env python3
"""A static HTTP/1.1 server on 127.0.0.1 that misbehaves on purpose, for the streamer's fault tests.

It serves --root like any static host, keep-alive included, but without Range support (a Range request
gets the whole file, as from `python3 -m http.server`), so a client must fall back to one file per tile.
Tile files (paths with a /q<quality>/ folder, tables excepted) whose name hashes into one of every
--every buckets get the --fault; with --once only their first request does, so a retry succeeds.
--fault-path applies the fault to that one path instead (e.g. the core .gltf or a mesh buffer).

Faults: 404, 500, reset (the connection is cut mid-body), stall (half the body, then silence),
truncate (a shorter body with a matching Content-Length), corrupt (the JPEG's first bytes overwritten),
redirect (302 to --location), endless (the file's bytes and then more, forever, with no length).

Writes its port to --port-file once listening; log lines of every fault go to stderr.
"""
import argparse
import hashlib
import os
import re
import socket
import struct
import sys
import threading
import time

from loopback_http import StaticHandler, serve

TILE = re.compile(r"/q\d+/\d+_\d+\.jpg$")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--port-file", required=True)
    ap.add_argument("--fault", choices=["none", "404", "500", "reset", "stall", "truncate", "corrupt", "redirect", "endless"], default="none")
    ap.add_argument("--location", help="where --fault redirect sends the client")
    ap.add_argument("--every", type=int, default=5, help="one tile in this many is faulty")
    ap.add_argument("--once", action="store_true", help="only the first request of a faulty tile fails")
    ap.add_argument("--fault-path", help="apply the fault to this request path only")
    args = ap.parse_args()
    root = os.path.realpath(args.root)
    seen = set()
    lock = threading.Lock()

    def faulty(path):
        if args.fault == "none":
            return False
        if args.fault_path is not None:
            hit = path == args.fault_path
        else:
            hit = bool(TILE.search(path)) and int(hashlib.sha1(path.encode()).hexdigest(), 16) % args.every == 0
        if not hit:
            return False
        with lock:
            first = path not in seen
            seen.add(path)
        return first or not args.once

    class Handler(StaticHandler):
        def do_GET(self):
            path = self.request_path()
            body = self.file_bytes(path)
            if body is None:
                return self.answer(404, b"not found")
            if not faulty(path):
                return self.answer(200, body)
            print(f"fault {args.fault}: {path}", file=sys.stderr, flush=True)
            if args.fault in ("404", "500"):
                return self.answer(int(args.fault), b"injected")
            if args.fault == "redirect":
                self.send_response(302)
                self.send_header("Location", args.location)
                self.send_header("Content-Length", "0")
                self.end_headers()
                return
            if args.fault == "endless":
                # The file's bytes, then more, forever, with no length to stop at: the client must.
                self.send_response(200)
                self.send_header("Content-Type", "application/octet-stream")
                self.end_headers()
                self.close_connection = True
                chunk = (body * (1 + 65536 // max(1, len(body))))[:65536]
                try:
                    self.wfile.write(body)
                    while True:
                        self.wfile.write(chunk)
                except (BrokenPipeError, ConnectionResetError):
                    return
            if args.fault == "truncate":
                return self.answer(200, body[: len(body) // 2])
            if args.fault == "corrupt":
                return self.answer(200, b"\x00\x11\x22\x33" + body[4:])
            self.send_response(200)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body[: len(body) // 2])
            self.wfile.flush()
            if args.fault == "stall":
                time.sleep(3600)  # the client must give up; the server thread dies with the process
            # reset: abort the connection (RST) rather than closing it cleanly
            self.connection.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            self.connection.close()
            self.close_connection = True

        def answer(self, status, body):
            self.send_response(status)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Content-Type", "application/octet-stream")
            self.end_headers()
            self.wfile.write(body)

    Handler.root = root
    serve(Handler, args.port_file)


if __name__ == "__main__":
    main()
