#!/usr/bin/env python3
"""A TCP proxy between ONE TraCI client and a SUMO server that counts the client's commands.

    python3 tests/live_tools/traci_proxy.py --listen PORT --to HOST:PORT --log FILE
        [--listen-host 127.0.0.1] [--connect-timeout 30]

Accepts one client on PORT, then connects to the server at HOST:PORT (retrying up to
--connect-timeout seconds, so the server may still be loading) and forwards the bytes both
ways unchanged. The client->server stream is decoded into TraCI messages (4-byte big-endian
length including itself, then commands) and commands (1 length byte, or 0 and a 4-byte
big-endian length; the length includes the length field(s) and the 1-byte command id; then
the content). When the client disconnects (and on SIGTERM) it writes FILE:

    {"commands": {"0x02": 50, ...},           # per command id
     "names": {"simulationStep": 50, "vehicle.getPosition": 812, "vehicle.add": 1, ...},
     "details": {"0xc4": {"vehicle.add": 1}, ...},   # names per command id
     "messages": 53, "complete": true}         # complete: no partial message left over

Names come from tests/live_tools/traci_names.py (SUMO's own constants and traci methods;
get/set commands are named by their variable, the first content byte). Then it exits 0.
See tests/live_tools/traci_mutations.py for the commands that change the simulation.
"""
import argparse
import json
import os
import signal
import socket
import struct
import sys
import threading
import time

from traci_names import TraciNames


class Decoder:
    def __init__(self):
        self.names = TraciNames()
        self.buf = bytearray()
        self.commands, self.by_name, self.details, self.messages = {}, {}, {}, 0
        self.lock = threading.RLock()  # RLock: the SIGTERM handler runs in the feeding thread

    def feed(self, data):
        with self.lock:
            self.buf += data
            while len(self.buf) >= 4:
                total = struct.unpack(">I", self.buf[:4])[0]
                if total < 4 or len(self.buf) < total:
                    break
                self._message(bytes(self.buf[4:total]))
                del self.buf[:total]

    def _message(self, msg):
        self.messages += 1
        i = 0
        while i < len(msg):
            length, head = msg[i], 1
            if length == 0:
                length, head = struct.unpack(">I", msg[i + 1:i + 5])[0], 5
            if length <= head or i + length > len(msg):
                self._count(-1, "malformed")
                return
            cid = msg[i + head]
            self._count(cid, self.names.name(cid, msg[i + head + 1:i + length]))
            i += length

    def _count(self, cid, name):
        key = "0x%02x" % cid if cid >= 0 else "malformed"
        self.commands[key] = self.commands.get(key, 0) + 1
        self.by_name[name] = self.by_name.get(name, 0) + 1
        d = self.details.setdefault(key, {})
        d[name] = d.get(name, 0) + 1

    def write(self, path):
        with self.lock:
            log = {"commands": self.commands, "names": self.by_name, "details": self.details,
                   "messages": self.messages, "complete": len(self.buf) == 0}
            tmp = path + ".tmp"
            with open(tmp, "w") as f:
                json.dump(log, f, indent=1, sort_keys=True)
                f.write("\n")
            os.replace(tmp, path)


def pump(src, dst, decoder=None):
    try:
        while True:
            data = src.recv(65536)
            if not data:
                break
            if decoder:
                decoder.feed(data)
            dst.sendall(data)
    except OSError:
        pass
    try:
        dst.shutdown(socket.SHUT_WR)
    except OSError:
        pass


def connect(host, port, timeout):
    end = time.time() + timeout
    while True:
        try:
            return socket.create_connection((host, port))
        except OSError:
            if time.time() > end:
                raise
            time.sleep(0.2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--listen", type=int, required=True)
    ap.add_argument("--listen-host", default="127.0.0.1")
    ap.add_argument("--to", required=True, help="HOST:PORT of the SUMO server")
    ap.add_argument("--log", required=True)
    ap.add_argument("--connect-timeout", type=float, default=30)
    a = ap.parse_args()
    host, _, port = a.to.rpartition(":")
    decoder = Decoder()

    def on_term(signum, frame):
        decoder.write(a.log)
        print("traci_proxy: terminated, log written to %s" % a.log, file=sys.stderr)
        os._exit(0)

    signal.signal(signal.SIGTERM, on_term)
    lsock = socket.socket()
    lsock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    lsock.bind((a.listen_host, a.listen))
    lsock.listen(1)
    client, peer = lsock.accept()
    lsock.close()
    try:
        server = connect(host or "localhost", int(port), a.connect_timeout)
    except OSError as e:
        print("traci_proxy: cannot reach the server %s: %s" % (a.to, e), file=sys.stderr)
        client.close()
        decoder.write(a.log)
        return 3
    for s in (client, server):
        s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    down = threading.Thread(target=pump, args=(server, client), daemon=True)
    down.start()
    pump(client, server, decoder)  # until the client disconnects
    down.join(timeout=30)
    client.close()
    server.close()
    decoder.write(a.log)
    print("traci_proxy: client %s:%d gone after %d messages; log in %s" % (peer[0], peer[1], decoder.messages, a.log))
    return 0


if __name__ == "__main__":
    sys.exit(main())
