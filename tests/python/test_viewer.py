"""The plan viewer (relayctl plan --html) in headless Chromium (Debian
`chromium`): the page loads without console errors, and screenshots at
t = 0, in mid-mission and at the end differ as they should. One browser run
per time (DOM and screenshot together): the machine is slow to start one."""
import json
import os
import re
import shutil
import subprocess

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def console_errors(stderr):
    return [line for line in stderr.splitlines()
            if "CONSOLE" in line and re.search(r"error|uncaught|exception", line, re.IGNORECASE)]


def text_of(dom, element_id):
    match = re.search(rf'id="{element_id}"[^>]*>([^<]*)<', dom)
    return match.group(1) if match else ""


def live_at(services, t, hold):
    return [s for s in services if s["start_s"] <= t <= max(s["end_s"], s["start_s"] + hold)]


@pytest.fixture(scope="module")
def views(tmp_path_factory):
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (docker/install-deps.sh test)")
    folder = tmp_path_factory.mktemp("viewer")
    html = folder / "plan.html"
    out = subprocess.run([os.environ["RELAYCTL_BINARY"], "plan", "--local", "--default-map", "--bs", "centre",
                          "--random-goals", "60", "--robots", "8", "--strategy", "C1", "--html", str(html),
                          "--json", "--quiet"], check=True, capture_output=True, text=True).stdout
    plan = json.loads(out)["plan"]
    hold = plan["mission_time_s"] / 100
    middle = sorted(plan["services"], key=lambda s: abs(s["start_s"] - plan["mission_time_s"] / 2))[0]
    times = {"start": 0.0, "middle": middle["start_s"] + hold / 2, "end": "end"}
    views = {}
    for name, t in times.items():
        shot = folder / f"{name}.png"
        result = subprocess.run(
            [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run",
             "--disable-extensions", "--window-size=1400,900", "--enable-logging=stderr", "--v=0",
             f"--screenshot={shot}", "--dump-dom", f"file://{html}#t={t}"],
            capture_output=True, text=True, timeout=120)
        views[name] = {"t": t, "dom": result.stdout, "stderr": result.stderr, "shot": shot}
    return html, plan, hold, views


def test_page_is_self_contained(views):
    html = views[0]
    text = html.read_text()
    assert "<script src" not in text and "<link" not in text
    assert not re.search(r"(src|href)=\"https?:", text)
    assert "/*RELAYPLAN_PLAN_DATA*/" not in text


def test_loads_without_console_errors(views):
    for name, view in views[3].items():
        assert 'data-ready="1"' in view["dom"], (name, view["stderr"][-2000:])
        assert console_errors(view["stderr"]) == [], name
        assert text_of(view["dom"], "errors") == "", name


def test_time_readouts(views):
    _, plan, hold, shown = views
    services = plan["services"]
    total = len(services)
    assert f"served 0 / {total} · live chains 0" in text_of(shown["start"]["dom"], "now")
    assert f"served {total} / {total}" in text_of(shown["end"]["dom"], "now")
    assert text_of(shown["end"]["dom"], "clock").startswith(f"t = {plan['mission_time_s']:.1f}")
    t = shown["middle"]["t"]
    served = sum(1 for s in services if s["start_s"] <= t)
    live = live_at(services, t, hold)
    assert 0 < served < total and live
    assert f"served {served} / {total} · live chains {len(live)}" in text_of(shown["middle"]["dom"], "now")


def decode_png(path):
    import png
    width, height, rows, _ = png.Reader(filename=str(path)).asRGBA8()
    return width, height, [bytes(row) for row in rows]


def changed_pixels(a, b):
    return sum(1 for row_a, row_b in zip(a, b) for i in range(0, len(row_a), 4) if row_a[i:i + 3] != row_b[i:i + 3])


def test_screenshots_differ_as_the_mission_goes_on(views):
    pytest.importorskip("png")
    shots = {name: decode_png(view["shot"]) for name, view in views[3].items()}
    for name, (width, height, _) in shots.items():
        assert (width, height) == (1400, 900), name
    start, middle, end = (shots[k][2] for k in ("start", "middle", "end"))
    # Robots moved, goals were filled in, a chain is live in the middle.
    assert changed_pixels(start, middle) > 200
    assert changed_pixels(middle, end) > 200
    assert changed_pixels(start, end) > 200
