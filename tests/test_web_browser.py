"""The web view in a real headless Chromium (Debian's ``chromium`` and ``chromium-driver``,
installed by scripts/setup.sh), driven by Selenium: a replayed trace's leaves, scrubbing,
pause/step/resume of a live run, and a push from the page that spawns a targeting branch.

Screenshots are kept as artifacts in ``tmp/artifacts/web`` (or ``$PLAYFUL_ARTIFACTS``); each
test prints where it wrote them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers import DATA, PLAYFUL, end, serve

pytestmark = pytest.mark.slow

REPO = Path(__file__).parent.parent
HELLO = REPO / "examples" / "hello.play"
MEMO = DATA / "vocab" / "memo.py"
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
ARTIFACTS = Path(os.environ.get("PLAYFUL_ARTIFACTS", REPO / "tmp" / "artifacts" / "web"))


@pytest.fixture(scope="module")
def browser():
    if not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists()):
        if os.environ.get("CI"):
            pytest.fail("chromium and chromium-driver are missing: run scripts/setup.sh")
        pytest.skip("chromium and chromium-driver are not installed (scripts/setup.sh installs them)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,900"):
        options.add_argument(argument)
    if os.geteuid() == 0:
        options.add_argument("--no-sandbox")  # Chromium refuses to run as root with its sandbox
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(30)
    yield driver
    driver.quit()


def screenshot(driver, name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    driver.save_screenshot(str(path))
    print(f"screenshot: {path}")
    return path


def wait_for(predicate, timeout: float = 20.0, what: str = "condition"):
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        try:
            last = predicate()
        except Exception as exc:  # noqa: BLE001 - the page is still changing
            last = exc
        if last and not isinstance(last, Exception):
            return last
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what} (last: {last!r})")


def texts(driver, css: str) -> list[str]:
    from selenium.webdriver.common.by import By

    return [e.text for e in driver.find_elements(By.CSS_SELECTOR, css)]


def statuses(driver) -> dict[str, str]:
    return driver.execute_script(
        "const out = {}; for (const g of document.querySelectorAll('#tree g.node[data-path]'))"
        " out[g.dataset.path] = g.dataset.status; return out;")


def seek(driver, t: float) -> None:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    box = driver.find_element(By.ID, "seek-time")
    box.clear()
    box.send_keys(str(t), Keys.ENTER)


def test_a_replayed_trace_shows_its_leaves_and_scrubbing_shows_that_time(browser, tmp_path):
    trace = tmp_path / "hello.jsonl"
    subprocess.run(PLAYFUL + ["run", str(HELLO), "--fast", "--duration", "6", "--trace", str(trace),
                              "--trace-values"], check=True, capture_output=True)
    process, url = serve(["view", str(trace)], tmp_path)
    try:
        browser.get(url)
        wait_for(lambda: len(statuses(browser)) == 7, what="the tree")
        leaves = set(statuses(browser)) - {"", "greeting", "chatting"}
        assert leaves == {"greeting/say", "chatting/count", "chatting/shout", "chatting/whisper"}
        assert wait_for(lambda: browser.find_element("id", "time").text == "6.00", what="the trace's end")
        seek(browser, 2.5)
        wait_for(lambda: texts(browser, "#running li") == ["chatting/count", "chatting/shout"], what="t = 2.5")
        assert statuses(browser)["chatting/whisper"] == "blocked"
        assert texts(browser, "#blocked li") == ["chatting/whisper waits for voice (held by chatting/shout)"]
        assert statuses(browser)["greeting"] == "inactive"
        assert "voice chatting/shout" in texts(browser, "#resources tbody tr")
        screenshot(browser, "replay_at_2.5s")
        seek(browser, 0.5)
        wait_for(lambda: texts(browser, "#running li") == ["greeting/say"], what="t = 0.5")
        assert statuses(browser)["greeting/say"] == "running" and statuses(browser)["chatting"] == "inactive"
        screenshot(browser, "replay_at_0.5s")
    finally:
        assert end(process) == 0


def test_pause_stops_the_tick_count_and_a_push_spawns_a_targeting_branch(browser, tmp_path):
    from selenium.webdriver.common.by import By

    shutil.copy(MEMO, tmp_path / "memo.py")
    (tmp_path / "s.play").write_text('import "memo.py"\nwriter | gone=100\n'
                                     "targeting ball: watcher\nidle, priority of 0.5\n")
    trace = tmp_path / "live.jsonl"
    process, url = serve(["run", "s.play", "--duration", "300", "--trace", str(trace), "--web", "0"], tmp_path)
    try:
        browser.get(url)
        wait_for(lambda: browser.find_element(By.ID, "mode").text == "live", what="the live page")
        wait_for(lambda: statuses(browser).get("watcher[ball:red]") == "running", what="ball:red's branch")
        browser.find_element(By.ID, "pause").click()
        wait_for(lambda: browser.find_element(By.ID, "mode").text == "paused", what="the pause")
        tick = int(browser.find_element(By.ID, "tick").text)
        time.sleep(1.0)
        assert int(browser.find_element(By.ID, "tick").text) == tick  # paused: the count stands still
        screenshot(browser, "live_paused")
        browser.find_element(By.ID, "step").click()
        wait_for(lambda: int(browser.find_element(By.ID, "tick").text) == tick + 1, what="one step")
        time.sleep(0.5)
        assert int(browser.find_element(By.ID, "tick").text) == tick + 1
        browser.find_element(By.ID, "push-type").send_keys("ball")
        browser.find_element(By.ID, "push-id").send_keys("blue")
        browser.find_element(By.ID, "push-attrs").send_keys('{"color": "blue", "x": 1.5}')
        browser.find_element(By.ID, "push").click()
        browser.find_element(By.ID, "resume").click()
        wait_for(lambda: browser.find_element(By.ID, "mode").text == "live", what="the resumed run")
        wait_for(lambda: "watcher[ball:blue]" in statuses(browser), what="the pushed key's branch")
        rows = wait_for(lambda: [r for r in texts(browser, "#memory tbody tr") if r.startswith("ball blue")],
                        what="the pushed key in memory")
        assert '{"color":"blue","x":1.5}' in rows[0]
        wait_for(lambda: int(browser.find_element(By.ID, "tick").text) > tick + 5, what="ticks after resume")
        screenshot(browser, "live_pushed")
        browser.execute_script('document.querySelector(\'#memory button.delete[data-key="ball:blue"]\').click()')
        wait_for(lambda: "watcher[ball:blue]" not in statuses(browser), what="the deleted key's branch gone")
    finally:
        assert end(process) == 0
    import json

    commands = [json.loads(line) for line in trace.read_text().splitlines() if '"command"' in line]
    assert [c["command"] for c in commands] == ["pause", "step", "push", "resume", "delete"]
    assert commands[2]["key"] == "ball:blue" and commands[2]["scheme"] == {"color": "blue", "x": 1.5}


XSS_PATHS = ('<<img src=x onerror="window.pwned=1">>',
             '<<TABLE><TR><TD HREF="javascript:window.pwned=2">click</TD></TR></TABLE>>')


@pytest.mark.parametrize("path", XSS_PATHS)
def test_a_crafted_path_in_an_ir_is_text_on_the_page_and_runs_nothing(browser, tmp_path, path):
    import json

    ir = tmp_path / "hello.json"
    subprocess.run([sys.executable, "-m", "playful.cli.playc", "compile", str(HELLO), "-o", str(ir)],
                   check=True, capture_output=True)
    data = json.loads(ir.read_text())
    data["sources"][0]["path"] = path  # not part of the IR's hash: the trace still matches
    ir.write_text(json.dumps(data))
    trace = tmp_path / "hello.jsonl"
    subprocess.run(PLAYFUL + ["run", str(HELLO), "--fast", "--duration", "2", "--trace", str(trace)],
                   check=True, capture_output=True)
    process, url = serve(["view", str(trace), "--script", str(ir)], tmp_path)
    try:
        browser.get(url)
        wait_for(lambda: len(statuses(browser)) == 7, what="the tree")
        for link in browser.find_elements("css selector", "#tree a"):
            try:
                link.click()
            except Exception:  # noqa: BLE001 - not clickable: nothing to follow either
                pass
        caption = browser.execute_script("return [...document.querySelectorAll('#tree text')]"
                                         ".map((t) => t.textContent).join('');")
        assert browser.execute_script("return window.pwned === undefined") and browser.current_url == url
        assert path in caption  # the caption, as written
    finally:
        assert end(process) == 0
