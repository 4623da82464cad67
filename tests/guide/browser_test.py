#!/usr/bin/env python3
"""`hns guide --serve` in a real browser: Debian's chromium, headless, driven through
its DevTools protocol over a pipe (chromium.py).

Two participants at once: alice selects seeker 1 and clicks the view's centre, then
her tab is closed mid-episode; bob selects seeker 2, clicks elsewhere and presses Esc.
The server is stopped, restarted with --resume, and alice (with her key; without it
her id is refused) finishes her session. The
test checks each file (the clicked waypoint in arena coordinates, the seeker under
control, the interventions, truncation, the participant), that nothing is mixed, and
that `hns guide --replay` of each file (the window's input path) writes the same bytes.

  browser_test.py HNS [SCREENSHOT.png]     exits 77 (skip) without chromium
"""
import os, re, shutil, signal, subprocess, sys, tempfile, time

import h5py
import numpy as np

from chromium import Browser, Page, skip_without_chromium

HNS = sys.argv[1]
SHOT = sys.argv[2] if len(sys.argv) > 2 else None
skip_without_chromium()

OVERRIDES = ["observation.size=48", "sim.time.episode_seconds=8"]
VIEW, EXTENT = 48 * 4, 25.5  # view pixels (guide.view_scale 4); the arena's half side with its walls
tmp = tempfile.mkdtemp(prefix="hns_browser_")
study = os.path.join(tmp, "study")


def serve(*extra):
    proc = subprocess.Popen([HNS, "guide", "--serve", "127.0.0.1:0", "--out", study, "--setting", "2v1",
                             "--episodes", "2", "--seed", "3", *extra, *OVERRIDES],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    line = proc.stdout.readline()
    m = re.search(r"http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+)", line)
    assert m, f"no serving line: {line!r}"
    return proc, int(m.group(1)), m.group(2)


def stop(proc):
    proc.send_signal(signal.SIGINT)
    out = proc.communicate(timeout=30)[0]
    assert proc.returncode == 0, out
    return out


class ParticipantPage(Page):
    """The participant's page: its view, its Start button, its phase text."""
    DESCRIBE = "document.getElementById('phase-text').textContent"

    def click_view(self, px, py, button="left"):
        """A click on view pixel (px, py): the canvas is shown scaled, so its centre on screen."""
        r = self.js("(() => { const r = document.getElementById('view').getBoundingClientRect();"
                    " return [r.left, r.top, r.width]; })()")
        s = r[2] / VIEW
        self.mouse(r[0] + (px + 0.5) * s, r[1] + (py + 0.5) * s, button)

    def start(self):
        self.wait("document.body.dataset.phase === 'break' && !document.getElementById('start').hidden", "the Start button")
        r = self.js("(() => { const r = document.getElementById('start').getBoundingClientRect();"
                    " return [r.left + r.width / 2, r.top + r.height / 2]; })()")
        self.mouse(*r)
        self.wait("document.body.dataset.phase === 'timed'", "the episode to start")
        self.wait("/s left/.test(document.getElementById('status').textContent)", "a status line")


def world(px, py):
    return (-EXTENT + (px + 0.5) / VIEW * 2 * EXTENT, EXTENT - (py + 0.5) / VIEW * 2 * EXTENT)


def episodes(path):
    f = h5py.File(path, "r")
    return f, [f["episodes"][n] for n in sorted(f["episodes"])]


def check_click(ep, seeker, px, py):
    c = ep["controller"][:]
    human = np.where(c[:, seeker] == 1)[0]
    assert len(human) >= 1, f"no human control on seeker {seeker}"
    others = [s for s in range(c.shape[1]) if s != seeker]
    assert (c[:, others] != 1).all(), "another seeker was under control"
    w = ep["waypoint"][human[0], seeker]
    assert np.allclose(w, world(px, py), atol=1e-5), f"waypoint {w} is not the clicked {world(px, py)}"
    assert ep.attrs["interventions"] >= 1
    return len(human)


browser = Browser(f"{tmp}/chrome")
server, port, token = serve()
try:
    url = f"http://127.0.0.1:{port}/?token={token}&participant="
    # A page without the token is refused.
    wrong = browser.open(f"http://127.0.0.1:{port}/?token=nope&participant=eve")
    wrong.wait("document.body && document.body.innerText.includes('access token')", "the refusal of a page without the token")
    assert not wrong.js("!!document.getElementById('view')"), "a page without the token was served"
    wrong.close()
    alice, bob = browser.open(url + "alice", ParticipantPage), browser.open(url + "bob", ParticipantPage)
    for page in (alice, bob):
        page.wait("document.getElementById('legend').rows.length >= 7", "the legend")
        legend = page.js("document.getElementById('legend').innerText")
        for words in ("left click", "right click", "Tab", "Space", "Esc"):
            assert words in legend, f"legend lacks {words!r}: {legend!r}"
    alice.start()
    bob.start()
    alice.key("1", "Digit1", "1", 49)
    alice.click_view(96, 96)
    bob.key("2", "Digit2", "2", 50)
    bob.click_view(40, 150)
    time.sleep(1.0)
    if SHOT:
        alice.screenshot(SHOT)
    bob.key("Escape", "Escape", None, 27)
    bob.wait("document.body.dataset.phase === 'break'", "bob's break after Esc")
    alice.close()  # mid-episode: kept, truncated
    time.sleep(0.5)
finally:
    out = stop(server)
print(out, end="")

# Restarted on the same folder: alice continues her own file and finishes it.
server, port, token = serve("--resume")
try:
    # Without her key (made at her first connection, kept in OUT/alice.key and in her link) the id is refused.
    eve = browser.open(f"http://127.0.0.1:{port}/?token={token}&participant=alice", ParticipantPage)
    eve.wait("/Disconnected/.test(document.getElementById('phase-text').textContent)", "the refusal")
    eve.close()
    key = open(os.path.join(study, "alice.key")).read().strip()
    alice = browser.open(f"http://127.0.0.1:{port}/?token={token}&participant=alice&key={key}", ParticipantPage)
    alice.start()
    alice.wait("document.body.dataset.phase === 'done'", "alice's done page", seconds=60)
    alice.close()
finally:
    print(stop(server), end="")
    browser.close()

f, (a0, a1) = episodes(os.path.join(study, "alice.h5"))
assert a0.attrs["truncated"] == 1 and "truncated" not in a1.attrs, "alice: the closed tab's episode is not the truncated one"
steps = check_click(a0, 0, 96, 96)
assert a0.attrs["participant"] == "alice" and a1.attrs["participant"] == "alice"
assert 0 < a0.attrs["session_minutes"] <= a1.attrs["session_minutes"]
g, (b0,) = episodes(os.path.join(study, "bob.h5.partial"))
assert b0.attrs["truncated"] == 1 and b0.attrs["participant"] == "bob"
check_click(b0, 1, 40, 150)
assert a0.attrs["seed"] != b0.attrs["seed"], "two participants played the same arena"
keys = b0["operator_inputs"][:]
assert [list(r[1:3]) for r in keys] == [[0, 50], [1, 0], [0, 27]], f"bob's inputs {keys.tolist()}"

# The window's input path replays each file to the same bytes.
for name, path in (("alice", os.path.join(study, "alice.h5")), ("bob", os.path.join(study, "bob.h5.partial"))):
    replay = os.path.join(tmp, name + "_replay.h5")
    subprocess.run([HNS, "guide", "--replay", path, "--setting", "2v1", "--out", replay, *OVERRIDES], check=True,
                   stdout=subprocess.DEVNULL)
    src, dst = h5py.File(path, "r")["episodes"], h5py.File(replay, "r")["episodes"]
    assert sorted(src) == sorted(dst)
    for ep in src:
        assert dict(src[ep].attrs) == dict(dst[ep].attrs), f"{name} {ep}: attributes differ"
        for key in src[ep]:
            assert np.array_equal(src[ep][key][:], dst[ep][key][:], equal_nan=True), f"{name} {ep}/{key} differs"
print(f"browser test: alice {steps} human steps, waypoint {world(96, 96)}, two files, replays identical")
if os.environ.get("HNS_KEEP_SCRATCH"):
    print(f"browser test: kept {tmp}")
else:
    shutil.rmtree(tmp, ignore_errors=True)
