#!/usr/bin/env python3
"""Opens HTML pages in headless Chromium and fails on what a reader would see broken.

For each page, through the DevTools protocol over a pipe (Python's standard library only):
  * any console error, uncaught exception or error logged by the browser;
  * any <img> that did not load or any <img>/<svg> (outermost) rendered with zero width
    or height, with every <details> opened first;
  * any animated SVG (SMIL <animate>) whose animated values are the same at two times;
  * any relative link to a file that does not exist, any #anchor with no element.

Usage: check_pages.py [--chromium PATH] [--screenshots DIR] PAGE.html...
Exit 0 when every page passes, 1 when some check fails (each failure printed), 3 when the
browser could not be driven.
"""

import argparse
import base64
import fcntl
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.parse
from pathlib import Path

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--remote-debugging-pipe",
    "--window-size=1200,900",
]

# Runs in the page: opens every <details>, measures the pictures, reads each animation's
# values twice, lists the links. Returns a JSON-able object.
CHECK_JS = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  document.querySelectorAll('details').forEach(d => d.open = true);
  await sleep(50);
  const where = el => {
    const fig = el.closest('figure');
    const cap = fig && fig.querySelector('figcaption');
    return (cap ? cap.textContent.trim().slice(0, 80) : el.tagName + ' #' + [...document.querySelectorAll(el.tagName)].indexOf(el));
  };
  const pictures = [];
  for (const el of document.querySelectorAll('img, svg')) {
    if (el.tagName.toLowerCase() === 'svg' && el.parentElement.closest('svg')) continue;
    const r = el.getBoundingClientRect();
    const loaded = el.tagName.toLowerCase() !== 'img' || (el.complete && el.naturalWidth > 0);
    pictures.push({ what: el.tagName.toLowerCase() + ' “' + where(el) + '”', width: r.width, height: r.height, loaded });
  }
  // An animated value as text: points, or a number/length.
  const value = (el, attr) => {
    if (attr === 'points' && el.animatedPoints) return [...el.animatedPoints].map(p => p.x.toFixed(4) + ',' + p.y.toFixed(4)).join(' ');
    const a = el[attr];
    if (a && a.animVal !== undefined) return String(a.animVal.value !== undefined ? a.animVal.value : a.animVal);
    return getComputedStyle(el).getPropertyValue(attr) || el.getAttribute(attr);
  };
  const svgs = [...document.querySelectorAll('svg')].filter(s => !s.parentElement.closest('svg') && s.querySelector('animate, animateTransform, animateMotion'));
  const read = s => [...s.querySelectorAll('animate')].map(a => value(a.parentElement, a.getAttribute('attributeName')));
  const first = svgs.map(read);
  const t0 = svgs.map(s => s.getCurrentTime());
  await sleep(900);
  const animations = svgs.map((s, i) => {
    const second = read(s);
    const changed = second.filter((v, k) => v !== first[i][k]).length;
    return { what: 'animation “' + where(s) + '”', animated: second.length, changed, t0: t0[i], t1: s.getCurrentTime() };
  });
  const links = [...document.querySelectorAll('a[href]')].map(a => {
    const href = a.getAttribute('href');
    return { href, anchor: href.startsWith('#') ? !!document.getElementById(decodeURIComponent(href.slice(1))) : null };
  });
  return { pictures, animations, links, title: document.title };
})()
"""


class Browser:
    """One Chromium process driven over --remote-debugging-pipe (fd 3 in, fd 4 out)."""

    def __init__(self, chromium):
        self.profile = tempfile.TemporaryDirectory(prefix="xcheck-browser-")
        to_child_r, self.to_child = os.pipe()
        self.from_child, from_child_w = os.pipe()

        def fds():
            # Chromium reads fd 3 and writes fd 4; copy both ends above 4 first, as either
            # may itself be 3 or 4.
            r = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
            w = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)

        self.proc = subprocess.Popen(
            [chromium, *FLAGS, f"--user-data-dir={self.profile.name}", "about:blank"],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=open(os.path.join(self.profile.name, "stderr.log"), "wb"),
            preexec_fn=fds,
            pass_fds=(3, 4),
        )
        os.close(to_child_r)
        os.close(from_child_w)
        self.reader = os.fdopen(self.from_child, "rb")
        self.next_id = 0
        self.events = []
        self.session = None

    def send(self, method, params=None, session=True, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        os.write(self.to_child, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            m = self.receive()
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)
        raise RuntimeError(f"{method}: no answer in {timeout} s")

    def receive(self):
        buf = bytearray()
        while True:
            b = self.reader.read(1)
            if not b:
                raise RuntimeError("the browser closed its pipe (see its stderr.log)")
            if b == b"\0":
                return json.loads(buf)
            buf += b

    def wait_event(self, method, timeout=60):
        deadline = time.monotonic() + timeout
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        while time.monotonic() < deadline:
            m = self.receive()
            if m.get("method") == method:
                return m
            self.events.append(m)
        raise RuntimeError(f"no {method} in {timeout} s")

    def open_page(self):
        targets = self.send("Target.getTargets", session=False)["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self.session = self.send("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True}, session=False)[
            "sessionId"
        ]
        for domain in ("Page", "Runtime", "Log"):
            self.send(f"{domain}.enable")

    def close(self):
        try:
            self.send("Browser.close", session=False, timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.profile.cleanup()


def console_errors(events):
    """The console errors, exceptions and browser errors among the recorded events."""
    out = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append("console." + p["type"] + ": " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            out.append("uncaught: " + d.get("exception", {}).get("description", d.get("text", "")))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            entry = p["entry"]
            out.append(f"browser error ({entry.get('source')}): {entry.get('text')} {entry.get('url', '')}".rstrip())
    return out


def check_links(page, links):
    failures = []
    for link in links:
        href = link["href"]
        if href.startswith("#"):
            if not link["anchor"]:
                failures.append(f"link {href}: no element has that id")
            continue
        url = urllib.parse.urlsplit(href)
        if url.scheme or url.netloc:
            continue  # not a file of the output folder
        target = (page.parent / urllib.parse.unquote(url.path)).resolve()
        if not target.is_file():
            failures.append(f"link {href}: {target} does not exist")
    return failures


def check_page(browser, page, screenshots):
    """The failures of one page, as lines."""
    browser.events = []
    browser.send("Page.navigate", {"url": page.resolve().as_uri()})
    browser.wait_event("Page.loadEventFired")
    res = browser.send("Runtime.evaluate", {"expression": CHECK_JS, "awaitPromise": True, "returnByValue": True})
    if "exceptionDetails" in res:
        return [f"the check script failed: {res['exceptionDetails']}"]
    r = res["result"]["value"]
    failures = console_errors(browser.events)
    for p in r["pictures"]:
        if not p["loaded"]:
            failures.append(f"{p['what']}: did not load")
        if p["width"] <= 0 or p["height"] <= 0:
            failures.append(f"{p['what']}: rendered {p['width']:.0f} × {p['height']:.0f} px")
    for a in r["animations"]:
        if a["changed"] == 0:
            failures.append(
                f"{a['what']}: none of its {a['animated']} animated values changed between "
                f"{a['t0']:.2f} s and {a['t1']:.2f} s"
            )
    failures += check_links(page, r["links"])
    if screenshots:
        metrics = browser.send("Page.getLayoutMetrics")
        size = metrics.get("cssContentSize") or metrics["contentSize"]
        shot = browser.send(
            "Page.captureScreenshot",
            {"format": "png", "captureBeyondViewport": True, "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}},
        )
        out = Path(screenshots) / (page.parent.name + "-" + page.stem + ".png")
        out.write_bytes(base64.b64decode(shot["data"]))
    print(
        f"{page}: {len(r['pictures'])} pictures, {len(r['animations'])} animations, {len(r['links'])} links, "
        + ("ok" if not failures else f"{len(failures)} failures")
    )
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--chromium", default=os.environ.get("CHROMIUM", "chromium"))
    ap.add_argument("--screenshots", help="write a full-page PNG of each page here")
    ap.add_argument("pages", nargs="+", type=Path)
    a = ap.parse_args()
    try:
        browser = Browser(a.chromium)
    except OSError as e:
        print(f"check_pages: cannot start {a.chromium}: {e}", file=sys.stderr)
        return 3
    failed = 0
    try:
        browser.open_page()
        for page in a.pages:
            if not page.is_file():
                print(f"FAIL {page}: no such file")
                failed += 1
                continue
            for f in check_page(browser, page, a.screenshots):
                print(f"FAIL {page}: {f}")
                failed += 1
    except RuntimeError as e:
        print(f"check_pages: the browser could not be driven: {e}", file=sys.stderr)
        return 3
    finally:
        browser.close()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
