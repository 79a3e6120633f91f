#!/usr/bin/python3
"""run.html and report.html in a real headless Chromium (CTest: browser.pages).

Makes a real run of the star whose first program carries hostile markup (a </pre><script> and an
<img onerror> in a comment and a string), and a real three-run sweep of the star with one run
lost (its directory removed, as when a cluster task never ran); then loads both pages and
checks the DOM: one card per run with a result, the lost run listed, every image decoded with a
non-zero size, every chart drawn, no console error, no exception, no request outside the page,
the programs shown exactly as written and never run, the tables sortable. Screenshots stay in
the output directory.

Skips (exit 77) where Chromium or python3-websocket is missing, unless MOPS_REQUIRE_BROWSER=1.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import page  # noqa: E402  (scripts/page.py)

HOSTILE = ("# </pre></details><script>document.title='pwned'</script>"
           "<img src=x onerror=\"document.title='pwned'\"> & &amp; \u00e9\n"
           "    _unused = '</script><b>not bold</b>'\n")

failures = []


def expect(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL: " + what)


def run(command, ok_codes=(0,)):
    r = subprocess.run(command, capture_output=True, text=True)
    if r.returncode not in ok_codes:
        raise SystemExit("command failed (%d): %s\n%s\n%s" % (r.returncode, " ".join(command), r.stdout, r.stderr))
    return r.stdout


def hostile_transcript(source, path):
    """The shipped star transcript with hostile markup in the first program (inside gen_plan)."""
    replies = yaml.safe_load(open(os.path.join(source, "assets", "transcripts", "draw_star_mops.yaml")))["replies"]
    first = replies[0]
    head, marker, body = first.partition("```python\n")
    assert marker, "the shipped transcript's first reply has no python block"
    lines = body.split("\n")
    at = next(i for i, l in enumerate(lines) if l.startswith("def gen_plan")) + 1
    lines.insert(at, "    " + HOSTILE.rstrip("\n"))
    replies[0] = head + marker + "\n".join(lines)
    with open(path, "w") as f:
        yaml.safe_dump({"replies": replies}, f, allow_unicode=True)


def check_common(facts, name):
    expect(not facts["problems"], "%s: no console error, exception or outside request: %s" % (name, facts["problems"]))
    expect(facts["images"], "%s: has images" % name)
    for image in facts["images"]:
        expect(image["complete"] and image["width"] > 0 and image["height"] > 0 and image["error"] is None,
               "%s: image %s decoded with a non-zero size (%s)" % (name, image["src"], image))
    for svg in facts["svgs"]:
        expect(svg["width"] > 0 and svg["height"] > 0 and svg["marks"] > 0, "%s: a chart drawn (%s)" % (name, svg))
    expect("pwned" not in facts["title"], "%s: no injected script ran (title %r)" % (name, facts["title"]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--mops", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()

    required = os.environ.get("MOPS_REQUIRE_BROWSER") == "1"
    chromium = page.find_chromium()
    try:
        import websocket  # noqa: F401
    except ImportError:
        websocket = None
    if chromium is None or websocket is None:
        what = "chromium" if chromium is None else "python3-websocket"
        print("SKIPPED: no %s here (scripts/setup.sh --browser installs it)" % what)
        return 1 if required else page.NOT_AVAILABLE

    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    star = os.path.join(os.path.abspath(args.source), "configs", "experiments", "draw_star.yaml")

    # A run with hostile markup in its program.
    transcript = os.path.join(out, "hostile_star.yaml")
    hostile_transcript(args.source, transcript)
    printed = run([args.mops, "run", star, "llm.options.transcript=" + transcript, "--out", os.path.join(out, "run")])
    run_page = os.path.join(out, "run", "run.html")
    expect(printed.split() == [os.path.join(out, "run"), run_page], "mops run prints its directory and run.html: %r" % printed)
    result = json.load(open(os.path.join(out, "run", "result.json")))

    # A sweep of three runs, one of them lost.
    sweep_file = os.path.join(out, "sweep.yaml")
    with open(sweep_file, "w") as f:
        yaml.safe_dump({"description": "the star, three seeds", "base": star, "seeds": [1, 2, 3],
                        "axes": {"optimizer": ["cmaes"]}}, f)
    sweep = os.path.join(out, "sweep")
    run([args.mops, "sweep", sweep_file, "--jobs", "2", "--out", sweep])
    manifest = json.load(open(os.path.join(sweep, "sweep.json")))
    lost = manifest["runs"][2]["dir"]
    shutil.rmtree(os.path.join(sweep, lost))
    for p in os.listdir(sweep):
        if p.startswith("run_") and os.path.isdir(os.path.join(sweep, p)):
            os.remove(os.path.join(sweep, p, "run.html"))  # report writes the pages it lacks
    report_out = run([args.mops, "report", sweep], ok_codes=(1,))  # 1: a run is missing
    report_page = os.path.join(sweep, "report.html")
    expect(report_out.strip().endswith(report_page), "mops report prints report.html's path")

    browser = page.Browser(chromium)
    try:
        facts = page.check(browser, run_page)
        check_common(facts, "run.html")
        attempts = result["per_attempt"]
        expect(facts["attempts"] == len(attempts), "run.html: one section per attempt (%d, %d)" % (facts["attempts"], len(attempts)))
        expect(len(facts["svgs"]) == len(attempts), "run.html: a cost chart per attempt (%d)" % len(facts["svgs"]))
        pictures = 1 + sum(1 for a in attempts if a.get("image"))
        expect(len(facts["images"]) == pictures, "run.html: the outcome and every fed-back picture (%d, %d)" % (len(facts["images"]), pictures))
        programs = [a["program"] for a in attempts if a.get("program")]
        expect(facts["programs"] == programs, "run.html: the programs exactly as written")
        expect(HOSTILE.split("\n")[0] in facts["programs"][0], "run.html: the hostile comment shown as text")
        expect(facts["scripts"] == 0, "run.html: no script element (%d)" % facts["scripts"])
        diff = browser.evaluate("document.querySelector('pre.diff') ? document.querySelector('pre.diff').textContent : ''")
        expect("+ " in diff and "- " in diff, "run.html: a diff to the previous attempt")
        feedback = browser.evaluate("Array.from(document.querySelectorAll('section.attempt details summary')).map(s => s.textContent)")
        expect(any("Feedback" in s for s in feedback), "run.html: the feedback sent")
        browser.screenshot(os.path.join(out, "run.png"))

        facts = page.check(browser, report_page)
        check_common(facts, "report.html")
        with_result = len(manifest["runs"]) - 1
        expect(facts["cards"] == with_result, "report.html: one card per run (%d, %d)" % (facts["cards"], with_result))
        expect(facts["missing"] == 1, "report.html: the lost run listed (%d)" % facts["missing"])
        missing = browser.evaluate("document.querySelector('#missing').textContent")
        expect(lost in missing and "missing" in missing, "report.html: the lost run listed with why: %r" % missing)
        links = browser.evaluate("Array.from(document.querySelectorAll('.run-card a')).map(a => a.href)")
        expect(len(links) == with_result and all(os.path.exists(l[len("file://"):]) for l in links),
               "report.html: every card links to its run.html: %s" % links)
        sort = ("(() => { const th = document.querySelector('#runs thead th:nth-child(5)'); th.click();"
                " const asc = Array.from(document.querySelectorAll('#runs tbody tr')).map(r => r.cells[4].dataset.v);"
                " th.click();"
                " const desc = Array.from(document.querySelectorAll('#runs tbody tr')).map(r => r.cells[4].dataset.v);"
                " return [asc, desc]; })()")
        asc, desc = browser.evaluate(sort)
        numbers = [float(v) for v in asc if v != ""]
        expect(numbers == sorted(numbers) and asc[-1] == "" and len(numbers) == with_result,
               "report.html: sorted by best cost, blanks last: %s" % asc)
        numbers = [float(v) for v in desc if v != ""]
        expect(numbers == sorted(numbers, reverse=True), "report.html: a second click reverses: %s" % desc)
        after = page.problems_of(browser, "file://" + report_page)
        expect(not after, "report.html: sorting raised nothing: %s" % after)
        browser.screenshot(os.path.join(out, "report.png"))
    finally:
        browser.close()

    print("screenshots: %s %s" % (os.path.join(out, "run.png"), os.path.join(out, "report.png")))
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
