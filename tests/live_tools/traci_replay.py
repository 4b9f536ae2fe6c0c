#!/usr/bin/env python3
"""Record one TraCI session with a real SUMO server, then play the server's part in it
with one answer replaced by hostile bytes (the fuzz test of `uabs live --connect`).

    python3 tests/live_tools/traci_replay.py record --listen PORT --to HOST:PORT --out SESSION.json
    python3 tests/live_tools/traci_replay.py serve --listen PORT --session SESSION.json
        --at K --mutation NAME [--seed S] [--log LOG.json]

record: a proxy for ONE client: forwards both ways unchanged and writes every request and
every answer (a TraCI message: 4-byte big-endian length counting itself, then commands) to
SESSION.json as hex, in order, when the client disconnects.

serve: a fake server for ONE client: answers request i with the recorded answer i while
the requests are the recorded ones, and answers request K with MUTATION (MUTATIONS below)
of answer K. A client that asks what the session did not (it diverged) is disconnected.
After the mutation the fake server closes the connection, or, for the silent mutations,
stays silent until the client leaves. LOG.json gets {"answered": K, "diverged": ...}.
A client that replays the session asks exactly what it asked when it was recorded, as long
as the answers are the same (the requests depend only on the answers).
"""
import argparse
import json
import random
import socket
import struct
import sys
import threading
import time

# The hostile answers, by name: (bytes to send, what the fake server does then).
# "close": closes the connection; "silent": sends nothing more until the client leaves.
PROTOCOL = ["zero", "tiny", "below-min", "negative", "huge", "truncated-close", "status-id", "status-result",
            "garbage-content", "random", "random-framed", "trailing"]
SILENT = ["silence", "long", "truncated-silent"]
MUTATIONS = PROTOCOL + SILENT + ["error", "close"]


def mutate(name, answer, rng):
    """(bytes, then) of mutation `name` of `answer` (a whole recorded message)."""
    body = answer[4:]
    if name == "zero":
        return b"\0\0\0\0", "silent"
    if name == "tiny":
        return struct.pack(">i", rng.randint(1, 4)) + body, "silent"
    if name == "below-min":
        return struct.pack(">i", rng.randint(5, 10)) + body, "silent"
    if name == "negative":
        return struct.pack(">i", rng.randint(-2 ** 31, -1)) + body, "silent"
    if name == "huge":
        return struct.pack(">i", rng.randint(2 ** 28 + 1, 2 ** 31 - 1)) + body, "silent"
    if name == "truncated-close":
        return answer[:rng.randint(1, len(answer) - 1)], "close"
    if name == "truncated-silent":
        return answer[:rng.randint(1, len(answer) - 1)], "silent"
    if name == "long":  # a length within bounds, more than what comes
        return struct.pack(">i", len(answer) + rng.randint(1, 4096)) + body, "silent"
    if name == "status-id":
        head = 5 if answer[4] == 0 else 1
        b = bytearray(answer)
        b[4 + head] = (b[4 + head] + rng.randint(1, 255)) % 256
        return bytes(b), "close"
    if name == "status-result":
        head = 5 if answer[4] == 0 else 1
        b = bytearray(answer)
        b[4 + head + 1] = rng.choice([r for r in range(2, 255)])
        return bytes(b), "close"
    if name == "garbage-content":
        # the status as sent, then random bytes where the rest was (at least 1)
        head = 5 if answer[4] == 0 else 1
        status_len = answer[4] if head == 1 else struct.unpack(">I", answer[5:9])[0]
        rest = max(1, len(answer) - 4 - status_len)
        junk = bytes(rng.randrange(256) for _ in range(rest))
        msg = answer[4:4 + status_len] + junk
        return struct.pack(">i", 4 + len(msg)) + msg, "close"
    if name == "random":
        return bytes(rng.randrange(256) for _ in range(rng.randint(1, 64))), "close"
    if name == "random-framed":
        junk = bytes(rng.randrange(256) for _ in range(rng.randint(7, 200)))
        return struct.pack(">i", 4 + len(junk)) + junk, "close"
    if name == "trailing":  # the answer, then the start of a length nobody asked for
        return answer + bytes(rng.randrange(256) for _ in range(rng.randint(1, 3))), "close"
    if name == "silence":
        return b"", "silent"
    if name == "error":  # SUMO's own error status to the request's command
        head = 5 if answer[4] == 0 else 1
        cid = answer[4 + head]
        text = b"fake server: this command failed"
        status = struct.pack(">BBB", 7 + len(text), cid, 0xFF) + struct.pack(">I", len(text)) + text
        return struct.pack(">i", 4 + len(status)) + status, "close"
    if name == "close":
        return b"", "close"
    raise ValueError("unknown mutation " + name)


def recv_message(sock):
    """One TraCI message (with its length), or None when the peer closed."""
    head = recv_exact(sock, 4)
    if head is None:
        return None
    total = struct.unpack(">i", head)[0]
    if total < 4:
        return head
    rest = recv_exact(sock, total - 4)
    return None if rest is None else head + rest


def recv_exact(sock, n):
    data = b""
    while len(data) < n:
        try:
            chunk = sock.recv(n - len(data))
        except OSError:
            return None
        if not chunk:
            return None
        data += chunk
    return data


def listen(port):
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind(("127.0.0.1", port))
    s.listen(1)
    return s


def record(listen_port, to, out):
    host, _, port = to.rpartition(":")
    lsock = listen(listen_port)
    client, _ = lsock.accept()
    lsock.close()
    server = socket.create_connection((host or "localhost", int(port)))
    requests, answers = [], []

    def down():
        while True:
            m = recv_message(server)
            if m is None:
                break
            answers.append(m.hex())
            client.sendall(m)
        try:
            client.shutdown(socket.SHUT_WR)
        except OSError:
            pass

    t = threading.Thread(target=down, daemon=True)
    t.start()
    while True:
        m = recv_message(client)
        if m is None:
            break
        requests.append(m.hex())
        server.sendall(m)
    t.join(timeout=30)
    with open(out, "w") as f:
        json.dump({"requests": requests, "answers": answers}, f)
    return 0


def serve(listen_port, session, at, mutation, seed, log=None):
    s = json.load(open(session))
    requests = [bytes.fromhex(h) for h in s["requests"]]
    answers = [bytes.fromhex(h) for h in s["answers"]]
    rng = random.Random(seed)
    lsock = listen(listen_port)
    client, _ = lsock.accept()
    lsock.close()
    client.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    state = {"answered": 0, "diverged": None, "mutation": mutation, "at": at}
    then = "close"
    for i in range(len(answers) + 1):
        m = recv_message(client)
        if m is None:
            state["diverged"] = "the client left before request %d" % i if i <= at else None
            then = None
            break
        if i >= len(requests) or m != requests[i]:
            state["diverged"] = "request %d differs from the recorded one" % i
            break
        if i < at:
            client.sendall(answers[i])
            state["answered"] = i + 1
            continue
        data, then = mutate(mutation, answers[i], rng)
        if data:
            client.sendall(data)
        break
    if then == "silent":
        client.settimeout(120)
        try:
            while client.recv(65536):
                pass
        except OSError:
            pass
    client.close()
    if log:
        with open(log, "w") as f:
            json.dump(state, f)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("--listen", type=int, required=True)
    r.add_argument("--to", required=True)
    r.add_argument("--out", required=True)
    v = sub.add_parser("serve")
    v.add_argument("--listen", type=int, required=True)
    v.add_argument("--session", required=True)
    v.add_argument("--at", type=int, required=True)
    v.add_argument("--mutation", choices=MUTATIONS, required=True)
    v.add_argument("--seed", type=int, default=0)
    v.add_argument("--log")
    a = ap.parse_args()
    if a.cmd == "record":
        return record(a.listen, a.to, a.out)
    return serve(a.listen, a.session, a.at, a.mutation, a.seed, a.log)


if __name__ == "__main__":
    sys.exit(main())
