"""Debian's chromium, headless, driven through its DevTools protocol over a pipe (the
standard library only): what the browser tests of `hns guide --serve` share.

  from chromium import Browser, Page, skip_without_chromium
"""
import json, os, shutil, subprocess, sys, time

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def skip_without_chromium():
    """Exits 77 (ctest's skip) where chromium is not installed."""
    if not CHROMIUM:
        print("SKIP: chromium not installed (scripts/setup installs it)")
        sys.exit(77)


class Browser:
    """Chromium with --remote-debugging-pipe: NUL-terminated JSON on fds 3 (in) and 4 (out)."""

    def __init__(self, user_data_dir):
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()
        # The shell puts the pipe's ends on fds 3 and 4, where chromium expects them (bash: dash takes
        # no fd above 9 in a redirection, and a test with sockets open has its pipes there).
        self.proc = subprocess.Popen(["/bin/bash", "-c", f'exec "$0" "$@" 3<&{to_chrome_r} 4>&{from_chrome_w}',
                                      CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu",
                                      "--remote-debugging-pipe", f"--user-data-dir={user_data_dir}",
                                      "--window-size=1000,700", "about:blank"],
                                     pass_fds=(to_chrome_r, from_chrome_w),
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.next_id, self.buffer = 0, b""

    def call(self, method, session=None, **params):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params}
        if session:
            msg["sessionId"] = session
        os.write(self.to_chrome, json.dumps(msg).encode() + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.from_chrome, 1 << 16)
                assert chunk, "chromium closed its pipe"
                self.buffer += chunk
            raw, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(raw)
            if reply.get("id") == self.next_id:
                assert "error" not in reply, f"{method}: {reply['error']}"
                return reply["result"]

    def open(self, url, page_class=None):
        target = self.call("Target.createTarget", url=url)["targetId"]
        session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        return (page_class or Page)(self, target, session)

    def close(self):
        self.proc.terminate()
        self.proc.wait(timeout=30)


class Page:
    # What a timed-out wait shows of the page.
    DESCRIBE = "document.body ? document.body.innerText.slice(0, 300) : ''"

    def __init__(self, browser, target, session):
        self.b, self.target, self.session = browser, target, session

    def js(self, expression):
        r = self.b.call("Runtime.evaluate", self.session, expression=expression, returnByValue=True)
        return r["result"].get("value")

    def wait(self, expression, what, seconds=30):
        end = time.time() + seconds
        while time.time() < end:
            if self.js(expression):
                return
            time.sleep(0.05)
        raise AssertionError(f"timed out waiting for {what}; the page shows: {self.js(self.DESCRIBE)!r}")

    def mouse(self, x, y, button="left"):
        for kind in ("mousePressed", "mouseReleased"):
            self.b.call("Input.dispatchMouseEvent", self.session, type=kind, x=x, y=y, button=button, clickCount=1)

    def key(self, key, code, text=None, vk=0):
        self.b.call("Input.dispatchKeyEvent", self.session, type="keyDown", key=key, code=code,
                    windowsVirtualKeyCode=vk, **({"text": text} if text else {}))
        self.b.call("Input.dispatchKeyEvent", self.session, type="keyUp", key=key, code=code, windowsVirtualKeyCode=vk)

    def screenshot(self, path):
        import base64
        shot = self.b.call("Page.captureScreenshot", self.session, format="png")["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(shot))

    def close(self):
        self.b.call("Target.closeTarget", targetId=self.target)
