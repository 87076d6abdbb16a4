#!/usr/bin/python3
"""End-to-end check of the validation report (issue 4), run by ctest.

1. `cablefit validate --only ward_rubber_payout_synthetic --out OUT`: a fit of one bundled
   experiment and its report (index.html, report.md, metrics.json), from the source tree.
2. metrics.json against docs/metrics.schema.json (python3-jsonschema), and the numbers it
   must hold for this experiment: every history has metrics, finite where they are defined,
   with plausible extremum, lag and amplitude values; then the buoy's Reynolds numbers and
   White's Cn at them (the only bundled test with flow normal to the cable).
3. index.html is valid HTML: no parse error of the HTML5 parsing algorithm (python3-html5lib),
   nothing HTML Tidy warns of (tidy -q -e), every id unique and every #reference (href,
   url()) resolving; it opens with the overview; the sparse payout record (146 samples) is
   drawn with its markers and its +-sigma band; the page stays within its size budget.
4. index.html in headless Chromium (Debian's chromium, --headless --no-sandbox, a fresh
   --user-data-dir): the DOM after loading must hold every figure, each an inline <svg>
   with drawn lines; the page must make no request (no src/href to anything but #anchors),
   and Chromium's log must show no console error. A screenshot is kept as the test's
   artifact in OUT/screenshot.png.
Exit status 0 on success; each failure is printed.

Usage: report_browser_check.py --cablefit BIN --source DIR --out DIR
"""
import argparse
import collections
import html.parser
import json
import re
import os
import shutil
import subprocess
import sys
import tempfile

import html5lib
import jsonschema


class Dom(html.parser.HTMLParser):
    """Counts figures, their SVGs and drawn lines (polylines, paths); collects external references."""

    def __init__(self):
        super().__init__()
        self.figures = []  # per <figure>: number of <svg> and of drawn lines
        self.in_figure = False
        self.references = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href", "xlink:href", "action", "data"):
            value = a.get(key)
            if value is not None and not value.startswith("#"):
                self.references.append(f"<{tag} {key}={value!r}>")
        if tag == "figure":
            self.in_figure = True
            self.figures.append({"svg": 0, "lines": 0})
        elif self.in_figure and tag == "svg":
            self.figures[-1]["svg"] += 1
        elif self.in_figure and tag == "polyline" and len(a.get("points", "").split()) >= 2:
            self.figures[-1]["lines"] += 1
        elif self.in_figure and tag == "path" and "l" in a.get("d", ""):  # reports/svg_compact.h
            self.figures[-1]["lines"] += 1

    def handle_endtag(self, tag):
        if tag == "figure":
            self.in_figure = False


# The one-experiment page's size budget: 39 kB at the commit that set it (two figures of a
# 146-sample record with markers and band, the overview and the tables); twice that fails,
# as the 5.6 MB pages of uncompacted PLplot SVG would.
PAGE_BUDGET_BYTES = 80_000


def html_checks(page, path):
    """Validity of index.html: the failures, as strings."""
    failures = []
    parser = html5lib.HTMLParser(strict=False)
    parser.parse(page)
    for position, code, data in parser.errors:
        failures.append(f"HTML parse error at line {position[0]}, column {position[1]}: {code} {data}")
    tidy = subprocess.run(["tidy", "-q", "-e", path], capture_output=True, text=True, timeout=120)
    if tidy.returncode != 0 or tidy.stderr.strip():
        failures.append(f"tidy -q -e exited with {tidy.returncode}: {tidy.stderr[-2000:]}")
    ids = collections.Counter(re.findall(r' id="([^"]*)"', page))
    failures += [f"id {i!r} appears {n} times" for i, n in ids.items() if n > 1]
    for ref in re.findall(r'href="#([^"]*)"', page) + re.findall(r"url\(#([^)]*)\)", page):
        if ref not in ids:
            failures.append(f"#{ref} is referenced but no element has that id")
    if 'id="overview"' not in page or page.find('id="overview"') > page.find('<h2 id="fit0"'):
        failures.append("the page does not open with its overview")
    first_figure = page[page.find("<figure>"):page.find("</figure>")]
    if 'fill="#D7D7D7"' not in first_figure:
        failures.append("the sparse record's figure has no +-sigma band")
    if "circle at each of its 146 samples" not in first_figure:
        failures.append("the sparse record's figure caption does not name its markers")
    if len(page.encode()) > PAGE_BUDGET_BYTES:
        failures.append(f"index.html is {len(page.encode())} bytes, over its budget of {PAGE_BUDGET_BYTES}")
    return failures


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--cablefit", required=True)
    p.add_argument("--source", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--chromium", default="/usr/bin/chromium")
    args = p.parse_args()
    failures = []
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)

    run = subprocess.run([args.cablefit, "validate", "--only", "ward_rubber_payout_synthetic", "--out", out, "--quiet"],
                         cwd=args.source, capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        print(f"FAIL: cablefit validate exited with {run.returncode}")
        return 1
    for name in ("index.html", "report.md", "metrics.json", "fits/ward_rubber_payout_synthetic/fit.json"):
        if not os.path.isfile(os.path.join(out, name)):
            failures.append(f"{name} was not written")

    # metrics.json: schema and content.
    with open(os.path.join(out, "metrics.json")) as f:
        metrics = json.load(f)
    with open(os.path.join(args.source, "docs", "metrics.schema.json")) as f:
        schema = json.load(f)
    try:
        jsonschema.validate(metrics, schema, cls=jsonschema.Draft202012Validator)
    except jsonschema.ValidationError as e:
        failures.append(f"metrics.json does not follow docs/metrics.schema.json: {e.message} at {list(e.path)}")
    experiment = metrics["fits"][0]["experiments"][0]
    if experiment["name"] != "ward_rubber_payout_synthetic":
        failures.append(f"metrics.json names experiment {experiment['name']}")
    for h in experiment["histories"]:
        for which in ("handbook", "fitted"):
            m = h[which]
            for key in ("rms_error", "normalised_rms_error", "lag_s"):
                if m[key] is None:
                    failures.append(f"{h['label']} {which}: {key} is null")
            if m["sprague_geers"]["C"] is None:
                failures.append(f"{h['label']} {which}: Sprague-Geers C is null")
        # The fitted model must match the data better than the handbook one (the synthetic
        # data were made with other coefficients than the case's): a check that the two
        # simulations are not swapped or equal.
        if not h["fitted"]["rms_error"] < h["handbook"]["rms_error"]:
            failures.append(f"{h['label']}: fitted RMS {h['fitted']['rms_error']} not below handbook {h['handbook']['rms_error']}")
        # Sanity of the extremum and phase numbers on this test: the fitted model follows
        # the data to within their noise (1.1 sigma), so no paired extremum can be off by
        # more than a second (the transient's dip lasts ~2 s) or by half the steady tension,
        # the lag is a small fraction of the 5 s record and well defined.
        fitted = h["fitted"]
        if not fitted["extrema"]:
            failures.append(f"{h['label']}: no extremum paired (the payout's tension dip must be)")
        for p in fitted["extrema"]:
            if abs(p["time_error_s"]) > 1.0 or abs(p["amplitude_error_pct"]) > 50:
                failures.append(f"{h['label']}: implausible extremum pair {p}")
        if abs(fitted["lag_s"]) > 0.25 or fitted["lag_correlation"] < 0.9:
            failures.append(f"{h['label']}: lag {fitted['lag_s']} s at correlation {fitted['lag_correlation']}")
    # The handbook comparison wired end to end, on the buoy (the only test with normal flow
    # past the cable). The Reynolds numbers themselves are checked against hand values in
    # report_test (ReynoldsTest); this is a plausibility band only: handbook.md puts the
    # 1.5 mm nylon at ~0.1 m/s (Re ~ 150) and the 50.8 mm sphere at up to 0.5 m/s (2.5e4);
    # the released buoy moves its cable faster than a steady tow (the drag-weighted median
    # here is ~360), so the bands are 50-450 and 5e2-5e4, and White's Cn between them
    # (1.17 at Re 450, 1.74 at 50) must be what the report lists.
    buoy_out = out + "_buoy"
    shutil.rmtree(buoy_out, ignore_errors=True)
    run = subprocess.run([args.cablefit, "validate", "--only", "meggitt_nylon_buoy_relaxation_synthetic", "--out",
                          buoy_out, "--quiet"], cwd=args.source, capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        failures.append(f"validate of the buoy exited with {run.returncode}: {run.stderr[-2000:]}")
    else:
        with open(os.path.join(buoy_out, "metrics.json")) as f:
            buoy = json.load(f)
        reynolds = {r["what"]: r for r in buoy["fits"][0]["experiments"][0]["reynolds"]}
        cable = reynolds["cable normal"]["p50"]
        sphere = reynolds["sphere"]["p50"]
        if cable is None or not 50 <= cable <= 450:
            failures.append(f"buoy: cable normal Re p50 {cable}, expected within 50-450")
        if sphere is None or not 5e2 <= sphere <= 5e4:
            failures.append(f"buoy: sphere Re p50 {sphere}, expected 5e2-5e4")
        cn = [c for c in buoy["fits"][0]["coefficients"] if c["coefficient"] == "Cn"][0]
        white = [h for h in cn["handbook"] if "White" in h["source"] or "cylinder" in h["source"].lower()]
        if not white or white[0]["value"] is None or not 1.17 <= white[0]["value"] <= 1.74:
            failures.append(f"buoy: White's Cn at the run's Re missing or implausible: {white}")

    with open(os.path.join(out, "index.html")) as f:
        page = f.read()
    expected_figures = 2 * len(experiment["histories"])
    failures += html_checks(page, os.path.join(out, "index.html"))
    for h in experiment["histories"]:
        if h["fitted_verdict"]["verdict"] != "within":
            failures.append(f"{h['label']}: the fitted model follows these data to their noise, yet its verdict is "
                            f"{h['fitted_verdict']}")

    # Headless Chromium: DOM after load, console log, screenshot.
    profile = tempfile.mkdtemp(prefix="cablefit-chromium-")
    try:
        common = [args.chromium, "--headless", "--no-sandbox", "--disable-gpu", f"--user-data-dir={profile}",
                  "--enable-logging=stderr", "--v=0", "--no-first-run"]
        url = "file://" + os.path.join(out, "index.html")
        dump = subprocess.run(common + ["--dump-dom", url], capture_output=True, text=True, timeout=120)
        if dump.returncode != 0:
            failures.append(f"chromium --dump-dom exited with {dump.returncode}: {dump.stderr[-2000:]}")
        console_errors = [line for line in dump.stderr.splitlines()
                          if "CONSOLE" in line and ("error" in line.lower() or "Uncaught" in line)]
        failures += [f"console error: {line}" for line in console_errors]
        dom = Dom()
        dom.feed(dump.stdout)
        if len(dom.figures) != expected_figures:
            failures.append(f"the page has {len(dom.figures)} figures, expected {expected_figures}")
        for i, fig in enumerate(dom.figures, 1):
            if fig["svg"] != 1 or fig["lines"] < 2:
                failures.append(f"figure {i} is empty or broken: {fig}")
        failures += [f"external reference {r}" for r in dom.references]
        shot = os.path.join(out, "screenshot.png")
        subprocess.run(common + [f"--screenshot={shot}", "--window-size=1200,2400", url], capture_output=True,
                       text=True, timeout=120)
        if not os.path.isfile(shot) or os.path.getsize(shot) < 20000:
            failures.append(f"no screenshot, or a blank one, at {shot}")
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    if "<script" in page:
        failures.append("index.html contains a script (it must read without JavaScript)")

    for f in failures:
        print("FAIL:", f)
    if not failures:
        print(f"report OK: {expected_figures} figures, schema valid; screenshot {os.path.join(out, 'screenshot.png')}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
