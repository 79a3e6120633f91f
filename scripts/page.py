#!/usr/bin/python3
"""Looks at a mops page (run.html, report.html) in headless Chromium, over the DevTools protocol.

  scripts/page.py screenshot runs/draw_star/<run>/run.html run.png   # the whole page as a PNG
  scripts/page.py check runs/draw_star/<run>/run.html                # what tests/browser checks

`check` loads the page and prints, as JSON: every image (decoded? its natural size), every inline
SVG's drawn size, the number of run cards, console errors and exceptions, and every request the
page made that was not to itself or a data: URI (a self-contained page makes none). Needs Debian's
`chromium` and `python3-websocket` (`scripts/setup.sh --browser`); run with /usr/bin/python3.
"""

import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

NOT_AVAILABLE = 77  # CTest's skip code


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    """One headless Chromium with one page, driven over its DevTools websocket."""

    def __init__(self, executable, width=1280, height=900):
        import websocket  # python3-websocket

        self.profile = tempfile.mkdtemp(prefix="mops-chromium-")
        self.log = open(os.path.join(self.profile, "chromium.log"), "wb")
        self.process = subprocess.Popen(
            [executable, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
             "--remote-debugging-port=0", "--remote-allow-origins=*", "--user-data-dir=" + self.profile,
             "--window-size=%d,%d" % (width, height), "about:blank"],
            stdout=subprocess.DEVNULL, stderr=self.log)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.time() + 60
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if self.process.poll() is not None or time.time() > deadline:
                self.close()
                raise RuntimeError("chromium did not start (see %s)" % self.log.name)
            time.sleep(0.05)
        port = int(open(port_file).read().split()[0])
        targets = []
        while not any(t.get("type") == "page" for t in targets):
            if time.time() > deadline:
                self.close()
                raise RuntimeError("chromium has no page target")
            with urllib.request.urlopen("http://127.0.0.1:%d/json/list" % port, timeout=10) as r:
                targets = json.load(r)
            time.sleep(0.05)
        url = next(t for t in targets if t.get("type") == "page")["webSocketDebuggerUrl"]
        self.ws = websocket.create_connection(url, timeout=60, suppress_origin=True)
        self.next_id = 0
        self.events = []
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(domain + ".enable")

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError("%s: %s" % (method, message["error"]))
                return message.get("result", {})
            if "method" in message:
                self.events.append(message)

    def wait_for(self, event, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if any(e["method"] == event for e in self.events):
                return
            self.ws.settimeout(max(0.1, deadline - time.time()))
            message = json.loads(self.ws.recv())
            if "method" in message:
                self.events.append(message)
        raise RuntimeError("no %s within %g s" % (event, timeout))

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, awaitPromise=True, returnByValue=True)
        if "exceptionDetails" in r:
            raise RuntimeError("page script failed: %s" % json.dumps(r["exceptionDetails"])[:2000])
        return r["result"].get("value")

    def open(self, path):
        self.events = []
        url = "file://" + os.path.abspath(path)
        self.call("Page.navigate", url=url)
        self.wait_for("Page.loadEventFired")
        return url

    def screenshot(self, png):
        metrics = self.call("Page.getLayoutMetrics")
        size = metrics.get("cssContentSize") or metrics["contentSize"]
        clip = {"x": 0, "y": 0, "width": size["width"], "height": min(size["height"], 16000), "scale": 1}
        shot = self.call("Page.captureScreenshot", format="png", captureBeyondViewport=True, clip=clip)
        with open(png, "wb") as f:
            f.write(base64.b64decode(shot["data"]))

    def close(self):
        try:
            self.process.terminate()
            self.process.wait(timeout=10)
        except Exception:
            self.process.kill()
        self.log.close()
        shutil.rmtree(self.profile, ignore_errors=True)


# What `check` measures on the loaded page: every image decoded (or its decode error), inline SVGs,
# cards, the title, and the text of the program blocks.
INSPECT = r"""
(async () => {
  const images = await Promise.all(Array.from(document.images).map(async (img) => {
    let error = null;
    try { await img.decode(); } catch (e) { error = String(e); }
    return {src: img.src.slice(0, 40), complete: img.complete, width: img.naturalWidth,
            height: img.naturalHeight, error: error};
  }));
  const svgs = Array.from(document.querySelectorAll('svg')).map((s) => {
    const r = s.getBoundingClientRect();
    return {width: r.width, height: r.height, marks: s.querySelectorAll('path,polyline').length};
  });
  return {
    title: document.title,
    images: images,
    svgs: svgs,
    cards: document.querySelectorAll('.run-card').length,
    missing: document.querySelectorAll('#missing li').length,
    attempts: document.querySelectorAll('section.attempt').length,
    programs: Array.from(document.querySelectorAll('pre.code')).map((p) => p.textContent),
    scripts: document.scripts.length,
  };
})()
"""


def problems_of(browser, url):
    """Console errors, exceptions and outside requests recorded since the page was opened."""
    problems = []
    for e in browser.events:
        m, p = e["method"], e.get("params", {})
        if m == "Runtime.exceptionThrown":
            problems.append("exception: " + json.dumps(p.get("exceptionDetails", {}))[:500])
        elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert", "warning"):
            problems.append("console %s: %s" % (p.get("type"), json.dumps(p.get("args", []))[:500]))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
            problems.append("log: " + p["entry"].get("text", "")[:500])
        elif m == "Network.requestWillBeSent":
            u = p.get("request", {}).get("url", "")
            if u != url and not u.startswith("data:"):
                problems.append("request: " + u[:200])
    return problems


def check(browser, path):
    url = browser.open(path)
    facts = browser.evaluate(INSPECT)
    facts["problems"] = problems_of(browser, url)
    return facts


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("screenshot", help="the whole page as a PNG")
    s.add_argument("page")
    s.add_argument("png")
    c = sub.add_parser("check", help="load the page and print what it shows and any problem, as JSON")
    c.add_argument("page")
    args = parser.parse_args()
    chromium = find_chromium()
    if chromium is None:
        print("page.py: no chromium on PATH (install it with scripts/setup.sh --browser)", file=sys.stderr)
        return NOT_AVAILABLE
    browser = Browser(chromium)
    try:
        if args.command == "screenshot":
            browser.open(args.page)
            browser.screenshot(args.png)
            print(args.png)
        else:
            facts = check(browser, args.page)
            print(json.dumps(facts, indent=1))
            return 1 if facts["problems"] else 0
    finally:
        browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
