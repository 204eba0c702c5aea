"""A minimal Chrome DevTools Protocol client for the site's browser test, standard library only.

It starts the system's Chromium (Debian's ``chromium`` package, or any ``chromium`` /
``chromium-browser`` / ``google-chrome`` on the PATH) headless with ``--remote-debugging-pipe``:
the protocol's JSON messages, each ended by a NUL byte, go to the browser on file descriptor 3
and come back on file descriptor 4, so no port, websocket or browser download is involved.

Import from a test module as ``from cdp import Browser, find_browser``.
"""

from __future__ import annotations

import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from typing import Any

__all__ = ["Browser", "find_browser", "CDPError"]

_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


class CDPError(RuntimeError):
    """The browser answered with an error, closed its pipe, or did not answer in time."""


def find_browser() -> str | None:
    """Path of a Chromium-family browser on the PATH (``$LTF_BROWSER`` first), or ``None``."""
    env = os.environ.get("LTF_BROWSER")
    if env:
        return shutil.which(env) or (env if os.path.isfile(env) else None)
    for name in _NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def _high(fd: int) -> int:
    """``fd`` moved to a number >= 10, so that putting the pipes on 3 and 4 in the child cannot clobber one."""
    new = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10)
    os.close(fd)
    return new


class Browser:
    """One headless browser with one page; ``events`` collects every event of the page's session."""

    def __init__(self, executable: str, *, timeout: float = 30.0) -> None:
        self.timeout = timeout
        self._profile = tempfile.mkdtemp(prefix="ltf-chromium-")
        to_r, self._to_w = (_high(fd) for fd in os.pipe())  # we write commands; the browser reads them on fd 3
        self._from_r, from_w = (_high(fd) for fd in os.pipe())  # the browser writes on fd 4; we read

        def fds() -> None:  # in the child, before exec
            os.dup2(to_r, 3)
            os.dup2(from_w, 4)

        args = [
            executable,
            "--headless",
            "--remote-debugging-pipe",
            "--no-sandbox",  # root in a container
            "--disable-gpu",
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--metrics-recording-only",
            f"--user-data-dir={self._profile}",
            "about:blank",
        ]
        self.proc = subprocess.Popen(
            args,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL if not os.environ.get("LTF_BROWSER_LOG") else None,
            preexec_fn=fds,
            close_fds=False,
        )
        os.close(to_r)
        os.close(from_w)
        self._buf = b""
        self._next = 0
        self.events: list[dict[str, Any]] = []
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(f"{domain}.enable", session=True)

    # ---- protocol ----------------------------------------------------------------------------------
    def _send(self, msg: dict[str, Any]) -> None:
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self._to_w, data)
            data = data[n:]

    def _read(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CDPError("the browser did not answer in time")
            ready, _, _ = select.select([self._from_r], [], [], left)
            if not ready:
                continue
            chunk = os.read(self._from_r, 1 << 16)
            if not chunk:
                raise CDPError(f"the browser closed its pipe (exit status {self.proc.poll()})")
            self._buf += chunk
        raw, _, self._buf = self._buf.partition(b"\0")
        return json.loads(raw)

    def call(self, method: str, *, session: bool = False, **params: Any) -> dict[str, Any]:
        """Send one command and wait for its answer (events meanwhile go to :attr:`events`)."""
        self._next += 1
        msg: dict[str, Any] = {"id": self._next, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        self._send(msg)
        deadline = time.monotonic() + self.timeout
        while True:
            m = self._read(deadline)
            if m.get("id") == self._next:
                if "error" in m:
                    raise CDPError(f"{method}: {m['error']}")
                return m.get("result", {})
            if "method" in m:
                self.events.append(m)

    def wait_for(self, *events: str, since: int = 0) -> dict[str, Any]:
        """The first event named one of ``events`` at or after index ``since`` of :attr:`events`."""
        deadline = time.monotonic() + self.timeout
        while True:
            for m in self.events[since:]:
                if m.get("method") in events:
                    return m
            m = self._read(deadline)
            if "method" in m:
                self.events.append(m)

    # ---- page --------------------------------------------------------------------------------------
    def goto(self, url: str) -> None:
        """Navigate and wait for the load event (or, for a fragment of the page shown, the scroll to it)."""
        mark = len(self.events)
        res = self.call("Page.navigate", session=True, url=url)
        if res.get("errorText"):
            raise CDPError(f"{url}: {res['errorText']}")
        self.wait_for("Page.loadEventFired", "Page.navigatedWithinDocument", since=mark)

    def eval(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page (exceptions raise :class:`CDPError`)."""
        res = self.call("Runtime.evaluate", session=True, expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in res:
            raise CDPError(f"{expression[:60]}: {res['exceptionDetails'].get('text')}")
        return res["result"].get("value")

    def problems(self, since: int = 0) -> list[str]:
        """Console errors, uncaught exceptions and failed loads among the events since ``since``."""
        out = []
        for m in self.events[since:]:
            p = m.get("params", {})
            if m["method"] == "Runtime.exceptionThrown":
                out.append("exception: " + str(p.get("exceptionDetails", {}).get("text")))
            elif m["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + " ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif m["method"] == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append(f"log: {p['entry'].get('text')} ({p['entry'].get('url', '')})")
            elif m["method"] == "Network.loadingFailed":
                out.append(f"failed load: {p.get('errorText')} ({p.get('type')})")
        return out

    def requests(self, since: int = 0) -> list[str]:
        """URLs the page requested since ``since``."""
        return [
            m["params"]["request"]["url"] for m in self.events[since:] if m["method"] == "Network.requestWillBeSent"
        ]

    def close(self) -> None:
        try:
            self.call("Browser.close")
        except (CDPError, OSError):
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(timeout=10)
        for fd in (self._to_w, self._from_r):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
