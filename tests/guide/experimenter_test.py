#!/usr/bin/env python3
"""The experimenter's page of `hns guide --serve` in headless chromium (chromium.py),
with eight live sessions.

A study of ten listed participants (--participants p1,...,p10, --practice 1,
--episodes 2). Eight of them are connected at once, each as a raw WebSocket client (a
participant's page without a browser: two cores would not carry eight chromium tabs),
and brought to a different place: at their first break, in practice, in the timed block
(paused with Space, so they stay there), at a break after practice or after an episode,
done. A ninth played its practice and left; the tenth never came. The experimenter's
page, loaded in chromium, must list all ten in the list's order with their connection,
phase, practice and episodes, as its JSON does; the participants' token opens neither,
and the refused connections join no one.

  experimenter_test.py HNS [SCREENSHOT.png]     exits 77 (skip) without chromium
"""
import base64, json, os, re, shutil, signal, socket, struct, subprocess, sys, tempfile, threading, time
import urllib.error, urllib.request

from chromium import Browser, skip_without_chromium

HNS = sys.argv[1]
SHOT = sys.argv[2] if len(sys.argv) > 2 else None
skip_without_chromium()

IDS = [f"p{i}" for i in range(1, 11)]
tmp = tempfile.mkdtemp(prefix="hns_experimenter_")
study = os.path.join(tmp, "study")


class Participant:
    """A participant without a browser: a raw WebSocket (RFC 6455), read on its own
    thread, which answers the server's pings (a client that does not is closed)."""

    def __init__(self, port, resource):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=30)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET {resource} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n")
                          .encode())
        head = b""
        while b"\r\n\r\n" not in head:  # a byte at a time: no frame is read with the head
            byte = self.sock.recv(1)
            assert byte, f"closed during the handshake: {head!r}"
            head += byte
        self.status = int(head.split()[1])
        self.sock.settimeout(None)
        self.phases, self.cond, self.send_lock, self.seen = [], threading.Condition(), threading.Lock(), 0
        if self.status == 101:
            threading.Thread(target=self._read, daemon=True).start()

    def _exact(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise EOFError
            data += chunk
        return data

    def _read(self):
        try:
            while True:
                b0, b1 = self._exact(2)
                n = b1 & 0x7F
                if n == 126:
                    n = struct.unpack(">H", self._exact(2))[0]
                elif n == 127:
                    n = struct.unpack(">Q", self._exact(8))[0]
                payload, op = self._exact(n), b0 & 0x0F
                if op == 1:
                    m = json.loads(payload)
                    if m.get("type") == "phase":
                        with self.cond:
                            self.phases.append(m["phase"])
                            self.cond.notify_all()
                elif op == 9:
                    self._send(0xA, payload)
                elif op == 8:
                    return
        except (EOFError, OSError):
            return

    def _send(self, op, data):
        mask = os.urandom(4)
        n = len(data)
        head = bytes([0x80 | op]) + (bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack(">H", n))
        with self.send_lock:
            self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def send(self, message):
        self._send(1, json.dumps(message).encode())

    def wait(self, phase, seconds=90):
        """Waits for a phase message of this phase after the last one waited for."""
        with self.cond:
            def seen():
                while self.seen < len(self.phases):
                    self.seen += 1
                    if self.phases[self.seen - 1] == phase:
                        return True
                return False
            assert self.cond.wait_for(seen, seconds), f"no {phase} phase (phases: {self.phases})"

    def play(self, playing="timed", then="break"):
        """Start, then the episode to its end."""
        self.wait("break")
        self.send({"type": "start"})
        self.wait(playing)
        self.wait(then)
        self.seen -= 1  # the break it ended on is the next play's

    def pause_in(self, playing):
        """Start, then Space: the episode waits, paused, in its phase."""
        self.wait("break")
        self.send({"type": "start"})
        self.wait(playing)
        self.send({"type": "key", "key": 32})

    def close(self):
        try:
            self._send(8, struct.pack(">H", 1000))
            self.sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        self.sock.close()


def get(url):
    try:
        with urllib.request.urlopen(url, timeout=10) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


# Each participant's way through the study, and the row it must leave on the page:
# (connection, phase, practice episodes, timed episodes).
SCRIPTS = {
    "p1": (lambda p: p.wait("break"), ("connected", "break", 0, 0)),
    "p2": (lambda p: p.wait("break"), ("connected", "break", 0, 0)),
    "p3": (lambda p: p.pause_in("practice"), ("connected", "practice", 0, 0)),
    "p4": (lambda p: (p.play("practice"), p.pause_in("timed")), ("connected", "timed block", 1, 0)),
    "p5": (lambda p: (p.play("practice"), p.play()), ("connected", "break", 1, 1)),
    "p6": (lambda p: (p.play("practice"), p.play(), p.play(then="done")), ("connected", "done", 1, 2)),
    "p7": (lambda p: p.play("practice"), ("connected", "break", 1, 0)),
    "p8": (lambda p: (p.play("practice"), p.play(), p.pause_in("timed")), ("connected", "timed block", 1, 1)),
    "p9": (lambda p: (p.play("practice"), p.wait("break"), p.close()), ("not connected", "break", 1, 0)),
}
EXPECTED = {id: row for id, (_, row) in SCRIPTS.items()}
EXPECTED["p10"] = ("not connected", "\u2014", None, None)

proc = subprocess.Popen([HNS, "guide", "--serve", "127.0.0.1:0", "--out", study, "--setting", "2v1", "--episodes",
                         "2", "--practice", "1", "--seed", "5", "--participants", ",".join(IDS),
                         "observation.size=32", "sim.time.episode_seconds=2"],
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
lines = [proc.stdout.readline() for _ in range(2 + len(IDS))]
browser, clients = None, []
try:
    m = re.search(r"serving http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]{32}) ", lines[0])
    assert m, f"no serving line: {lines[0]!r}"
    port, token = int(m.group(1)), m.group(2)
    m = re.fullmatch(rf"guide: experimenter: http://127\.0\.0\.1:{port}/experimenter\?token=([0-9a-f]{{32}})\n", lines[1])
    assert m, f"no experimenter line: {lines[1]!r}"
    experimenter = m.group(1)
    assert experimenter != token
    links = {}
    for id, line in zip(IDS, lines[2:]):
        m = re.fullmatch(rf"guide: participant {id}: (http://127\.0\.0\.1:{port}/\?token={token}&participant={id}"
                         r"&key=([0-9a-f]{32}))\n", line)
        assert m, f"no link line for {id}: {line!r}"
        assert open(os.path.join(study, id + ".key")).read().strip() == m.group(2), f"{id}: the link's key is not kept"
        links[id] = m.group(1)
    base = f"http://127.0.0.1:{port}"

    # The participants' token, a wrong one or none: 403, for the page and the JSON alike;
    # the experimenter's token opens no participant's page or session; unlisted ids join nothing.
    for path in ("/experimenter", "/experimenter.json"):
        for query in (f"?token={token}", "?token=0123", ""):
            status, body = get(base + path + query)
            assert status == 403, f"{path}{query}: {status} {body!r}"
    assert get(f"{base}/?token={experimenter}&participant=p1")[0] == 403
    for resource in (f"/ws?token={experimenter}&participant=p1", f"/ws?token={token}&participant=eve",
                     f"/ws?token={token}&participant=p1", "/ws?participant=p1"):
        refused = Participant(port, resource)
        assert refused.status == 403, f"{resource}: {refused.status}"
        refused.close()

    # Nine participants through their scripts at once (each on its own thread).
    for id in SCRIPTS:
        clients.append((id, Participant(port, "/ws?" + links[id].split("?", 1)[1])))
    errors = []

    def run(id, client):
        try:
            SCRIPTS[id][0](client)
        except Exception as e:  # reported below, with the others
            errors.append(f"{id}: {e}")
    threads = [threading.Thread(target=run, args=c) for c in clients]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=180)
    assert not errors, errors

    # The experimenter's page, in chromium: its rendered list, read back from the DOM.
    browser = Browser(f"{tmp}/chrome")
    denied = browser.open(f"{base}/experimenter?token={token}")
    denied.wait("document.body && document.body.innerText.includes(\"experimenter's link\")",
                "the refusal of the participants' token")
    assert not denied.js("!!document.getElementById('participants')"), "the participants' token opened the page"
    denied.close()
    page = browser.open(f"{base}/experimenter?token={experimenter}")
    want = [[id, *map(lambda v: "" if v is None else str(v), EXPECTED[id])] for id in IDS]
    read = """Array.from(document.querySelectorAll('#participants tbody tr')).map((tr) =>
        ['id', 'connection', 'phase', 'practice', 'episodes'].map((c) => tr.querySelector('td.' + c).textContent))"""
    # Practice and episodes cells read "N / target"; the test compares their N.
    shown = lambda: [[r[0], r[1], r[2], r[3].split(" / ")[0].replace("\u2014", ""),
                      r[4].split(" / ")[0].replace("\u2014", "")] for r in page.js(read) or []]
    end = time.time() + 30
    while shown() != want and time.time() < end:
        time.sleep(0.2)
    assert shown() == want, "the page lists\n" + "\n".join(map(str, shown())) + "\nnot\n" + "\n".join(map(str, want))
    summary = page.js("document.getElementById('summary').textContent")
    assert summary.startswith("10 participants, 8 connected, 1 done; target 2 episodes after 1 practice"), summary
    rows = page.js("Array.from(document.querySelectorAll('#participants tbody tr')).map((tr) => tr.dataset.id)")
    assert rows == IDS, rows
    if SHOT:
        page.screenshot(SHOT)

    # The same as JSON, for scripts.
    status, body = get(f"{base}/experimenter.json?token={experimenter}")
    assert status == 200, status
    data = json.loads(body)
    assert data["targets"] == {"practice": 1, "episodes": 2, "minutes": None}, data["targets"]
    assert data["counts"] == {"participants": 10, "connected": 8, "done": 1}, data["counts"]
    for p in data["participants"]:
        connection, phase, practice, episodes = EXPECTED[p["id"]]
        assert p["connected"] == (connection == "connected") and p["practice_episodes"] == practice, p
        assert p["episodes"] == episodes, p
    played = {p["id"]: p for p in data["participants"]}
    assert played["p6"]["minutes"] > 0 and played["p6"]["steps"] >= 20 and played["p6"]["max_late_ms"] is not None
    assert played["p1"]["last_input_s"] is None and played["p5"]["last_input_s"] >= 0
    assert played["p10"]["joined"] is False and played["p10"]["phase"] is None
    page.close()
finally:
    for _, c in clients:
        c.close()
    if browser:
        browser.close()
    proc.send_signal(signal.SIGINT)
    out = "".join(lines) + proc.communicate(timeout=60)[0]
print(out, end="")
assert proc.returncode == 0, out
joined = re.findall(r"guide: participant (\S+) joined", out)
assert sorted(joined) == sorted(SCRIPTS), f"joined: {joined} (a refused connection joined someone?)"
print("experimenter test: 10 listed, 8 connected, page and JSON agree with every session")
if os.environ.get("HNS_KEEP_SCRATCH"):
    print(f"experimenter test: kept {tmp}")
else:
    shutil.rmtree(tmp, ignore_errors=True)
