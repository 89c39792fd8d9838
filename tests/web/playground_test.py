#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The web playground (GET / of evasion-server) in a real browser: Debian's headless
Chromium driven by chromedriver through python3-selenium, against the real server binary
started on free loopback ports. Every number the page shows is checked against the same
request sent to the JSON API directly.

Exit code 77 (ctest: skipped) only when Chromium cannot start on this machine; any other
problem, a missing selenium included, fails. Screenshots go to $EVASION_WEB_OUT;
EVASION_UPDATE_SCREENSHOT=1 also writes docs/figures/playground.png.
Environment: EVASION_SERVER, EVASION_CLI (binaries), EVASION_CHROMIUM, EVASION_CHROMEDRIVER.
"""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tests", "e2e"))
import harness  # noqa: E402  (tests/e2e/harness.py: the real server on free ports)

from selenium import webdriver  # noqa: E402
from selenium.common.exceptions import TimeoutException, WebDriverException  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

CHROMIUM = os.environ.get("EVASION_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("EVASION_CHROMEDRIVER", "/usr/bin/chromedriver")
CLI = os.environ.get("EVASION_CLI", os.path.join(REPO, "build", "bin", "evasion"))
OUT = os.environ.get("EVASION_WEB_OUT", tempfile.gettempdir())
SKIP = 77
WAIT_S = 20

# Console entries a test provokes on purpose: the browser logs every 4xx answer of fetch.
EXPECTED_RESOURCE_ERROR = "Failed to load resource: the server responded with a status of"


def start_chromium(profile):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage", f"--user-data-dir={profile}",
                 "--window-size=1440,1500"]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def post(server, path, body):
    status, text, _ = harness.http("POST", server.url(path), json.dumps(body))
    return status, json.loads(text)


class PlaygroundTest(unittest.TestCase):
    server = None
    driver = None

    @classmethod
    def setUpClass(cls):
        cls.server = harness.Server().__enter__()
        cls.driver = DRIVER

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        assert cls.server.proc.returncode == 0, cls.server.read_log()

    # -- helpers --------------------------------------------------------------------

    def open_page(self):
        self.driver.get(self.server.url("/"))
        self.wait_for(lambda d: self.total_text() not in ("", "–") and
                      len(self.markers()) == len(self.evader_handles()) > 0,
                      "the default example is solved")
        self.driver.get_log("browser")  # start each test with an empty console

    def wait_for(self, predicate, what, timeout=WAIT_S):
        try:
            return WebDriverWait(self.driver, timeout, poll_frequency=0.05).until(
                lambda d: predicate(d))
        except TimeoutException:
            self.fail(f"timed out after {timeout} s waiting until {what}; console: "
                      f"{self.driver.get_log('browser')}")

    def by(self, css):
        return self.driver.find_elements(By.CSS_SELECTOR, css)

    def markers(self):
        return self.by('#plane [data-role="intercept"]')

    def evader_handles(self):
        return self.by('#plane [data-role="evader"]')

    def total_text(self):
        e = self.by('[data-role="total-time"]')
        return e[0].text.strip() if e else ""

    def exported_scenario(self):
        self.driver.find_element(By.ID, "export").click()
        return json.loads(self.driver.find_element(By.ID, "json").get_property("value"))

    def console_errors(self, allow_resource_errors=False):
        entries = [e for e in self.driver.get_log("browser") if e["level"] == "SEVERE"]
        if allow_resource_errors:
            entries = [e for e in entries if EXPECTED_RESOURCE_ERROR not in e["message"]]
        return entries

    def set_input(self, element_id, value):
        e = self.driver.find_element(By.ID, element_id)
        e.clear()
        e.send_keys(str(value))
        e.send_keys(Keys.TAB)  # fires "change"

    def screenshot(self, name):
        os.makedirs(OUT, exist_ok=True)
        path = os.path.join(OUT, name)
        # The whole page: grow the window to the document's height first.
        height = self.driver.execute_script("return document.documentElement.scrollHeight")
        self.driver.set_window_size(1440, min(int(height) + 140, 4000))
        try:
            self.assertTrue(self.driver.save_screenshot(path), path)
        finally:
            self.driver.set_window_size(1440, 1500)
        with open(path, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(path), 20000, "an empty-looking screenshot")
        return path

    def assertCloseRel(self, got, want, rel, what):
        self.assertLessEqual(abs(got - want), rel * max(1.0, abs(want)),
                             f"{what}: page {got} vs API {want}")

    # -- the tests ------------------------------------------------------------------

    def test_b_page_loads_with_no_console_errors(self):
        self.driver.get(self.server.url("/"))
        self.wait_for(lambda d: len(self.markers()) > 0, "intercept markers appear")
        self.wait_for(lambda d: self.by('[data-role="bound-curve"]'), "the bound is drawn")
        errors = self.console_errors()
        self.assertEqual(errors, [], "console errors on load")
        self.assertEqual(self.by("#general-error")[0].is_displayed(), False)
        self.screenshot("playground.png")
        if os.environ.get("EVASION_UPDATE_SCREENSHOT") == "1":
            shutil.copy(os.path.join(OUT, "playground.png"),
                        os.path.join(REPO, "docs", "figures", "playground.png"))

    def test_c_default_example_matches_the_api(self):
        self.open_page()
        scenario = self.exported_scenario()
        n = len(scenario["evaders"])
        self.assertGreaterEqual(n, 3)
        self.assertEqual(len(self.markers()), n)
        status, want = post(self.server, "/v1/strategy", scenario)
        self.assertEqual(status, 200, want)
        self.assertCloseRel(float(self.total_text()), want["total_time"], 1e-9, "total time")
        # The markers are numbered in capture order and sit at the API's capture times.
        times = sorted((int(m.get_attribute("data-order")), float(m.get_attribute("data-time")))
                       for m in self.markers())
        self.assertEqual([k for k, _ in times], list(range(1, n + 1)))
        for (_, t), c in zip(times, want["intercepts"]):
            self.assertCloseRel(t, c["time"], 1e-12, "capture time")
        # The comparison (SEQ_GREC by default) and the ratio of the totals.
        other = dict(scenario, algorithm="ALGORITHM_SEQ_GREC")
        status, want2 = post(self.server, "/v1/strategy", other)
        self.assertEqual(status, 200, want2)
        ratio = self.wait_for(lambda d: self.by('[data-role="ratio"]'), "the ratio is shown")
        self.assertCloseRel(float(ratio[0].text), want["total_time"] / want2["total_time"],
                            1e-5, "ratio EXACT / SEQ_GREC")
        self.assertEqual(self.console_errors(), [])

    def test_d_a_click_adds_an_evader_and_solving_again_gives_n_plus_1_markers(self):
        self.open_page()
        n = len(self.markers())
        plane = self.driver.find_element(By.ID, "plane")
        size = plane.size
        # An empty spot: right of centre, in the upper half (the offsets are from the centre).
        ActionChains(self.driver).move_to_element_with_offset(
            plane, int(size["width"] * 0.38), int(-size["height"] * 0.36)).click().perform()
        self.wait_for(lambda d: len(self.evader_handles()) == n + 1, "the evader is placed")
        self.driver.find_element(By.ID, "solve").click()
        self.wait_for(lambda d: len(self.markers()) == n + 1, f"{n + 1} markers")
        scenario = self.exported_scenario()
        self.assertEqual(len(scenario["evaders"]), n + 1)
        status, want = post(self.server, "/v1/strategy", scenario)
        self.assertEqual(status, 200, want)
        self.wait_for(lambda d: self.total_text() and
                      abs(float(self.total_text()) - want["total_time"]) <=
                      1e-9 * max(1, want["total_time"]), "the total matches the API")
        # Delete it again with the keyboard: back to n.
        self.driver.find_element(By.TAG_NAME, "body").send_keys(Keys.DELETE)
        self.wait_for(lambda d: len(self.evader_handles()) == n, "the evader is deleted")
        self.wait_for(lambda d: len(self.markers()) == n, f"{n} markers after the delete")
        self.assertEqual(self.console_errors(), [])

    def test_e_a_bad_u_max_shows_the_api_message_at_the_field(self):
        self.open_page()
        scenario = self.exported_scenario()
        status, err = post(self.server, "/v1/strategy", dict(scenario, u_max=1.5))
        self.assertEqual(status, 400, err)
        self.set_input("u_max", "1.5")
        self.driver.find_element(By.ID, "solve").click()
        # The error body names the field (issue #8): the message sits at u_max.
        self.assertEqual(err.get("field"), "u_max", f"error body {err}")
        box = self.wait_for(
            lambda d: [e for e in self.by('[data-error-for="u_max"]')
                       if err["message"] in e.text], "the message appears at u_max")
        self.assertTrue(box[0].is_displayed())
        self.assertEqual(self.driver.find_element(By.ID, "u_max")
                         .get_attribute("aria-invalid"), "true")
        self.assertEqual(self.markers(), [], "no intercepts drawn for a rejected request")
        self.assertEqual(self.console_errors(allow_resource_errors=True), [])
        self.screenshot("playground-error.png")
        # A good value clears the message.
        self.set_input("u_max", "0.6")
        self.wait_for(lambda d: len(self.markers()) == len(scenario["evaders"]), "solved again")
        self.wait_for(lambda d: not self.by("#general-error")[0].is_displayed() and
                      not self.by('[data-error-for="u_max"]')[0].is_displayed(),
                      "the error is cleared")

    def test_f_the_bound_panel_draws_its_curve(self):
        self.open_page()
        curve = self.wait_for(lambda d: self.by('[data-role="bound-curve"]'), "the curve")
        n = len(self.evader_handles())
        points = curve[0].get_attribute("points").split()
        self.assertEqual(len(points), n + 1, "one point per n_max = 0..n")
        area = float(self.driver.find_element(By.ID, "bound-area")
                     .get_attribute("placeholder").split(":")[1])
        scenario = self.exported_scenario()
        status, want = post(self.server, "/v1/upper-bound", {
            "n": n, "u_min": scenario["u_min"], "u_max": scenario["u_max"], "area": area,
            "delta_x": 0, "delta_y": 0})
        self.assertEqual(status, 200, want)
        self.assertTrue(self.by('[data-role="bound-star"]'))
        self.assertTrue(self.by('[data-role="bound-argmax"]'))
        summary = self.driver.find_element(By.ID, "bound-summary").text
        self.assertIn(f"n_max* = {want['n_max_star']}", summary)
        self.assertIn(f"argmax n_max = {want['n_max_argmax']}", summary)
        # The curve's highest point is the argmax (SVG y grows downwards).
        ys = [float(p.split(",")[1]) for p in points]
        self.assertEqual(ys.index(min(ys)), want["n_max_argmax"])
        self.assertEqual(self.console_errors(), [])

    def test_g_plan_draws_routes_or_says_it_is_not_available(self):
        self.open_page()
        plane = self.driver.find_element(By.ID, "plane")
        self.driver.find_element(
            By.CSS_SELECTOR, 'input[name="tool"][value="pursuer"]').click()
        ActionChains(self.driver).move_to_element_with_offset(
            plane, int(-plane.size["width"] * 0.38), int(plane.size["height"] * 0.3)
        ).click().perform()
        self.wait_for(lambda d: len(self.by('#plane [data-role="pursuer"]')) == 2,
                      "a second pursuer")
        self.driver.find_element(By.ID, "plan").click()
        status_el = self.wait_for(
            lambda d: [e for e in self.by('[data-role="plan-status"]')
                       if e.get_attribute("data-state") in ("planned", "unavailable", "error")],
            "the plan answer")[0]
        scenario = self.exported_scenario()
        # The page's own request, rebuilt: both pursuers, all evaders.
        self.assertEqual(len(self.by('#points tr[data-row^="pursuers"]')), 2)
        status, want = post(self.server, "/v1/plan", {
            "pursuers": [self.pursuer_from_table(0), self.pursuer_from_table(1)],
            "evaders": scenario["evaders"], "u_min": scenario["u_min"],
            "u_max": scenario["u_max"]})
        if status == 404:
            self.assertEqual(status_el.get_attribute("data-state"), "unavailable")
            self.assertIn("not available", status_el.text)
            self.assertEqual(self.console_errors(allow_resource_errors=True), [])
        else:
            self.assertEqual(status, 200, want)
            self.assertEqual(status_el.get_attribute("data-state"), "planned", status_el.text)
            self.assertEqual(len(self.by('#plan-plane [data-role="plan-intercept"]')),
                             len(scenario["evaders"]))
            makespan = float(self.driver.find_element(By.ID, "makespan").text)
            self.assertCloseRel(makespan, want["makespan"], 1e-9, "makespan")
            self.assertEqual(self.console_errors(), [])

    def test_i_the_token_field_sends_a_bearer_header(self):
        self.open_page()
        # Record what the page hands to fetch (the server does not check tokens yet).
        self.driver.execute_script("""
            window.__sent = [];
            const fetch0 = window.fetch;
            window.fetch = (path, init) => {
              window.__sent.push([path, (init && init.headers || {}).Authorization || null]);
              return fetch0(path, init);
            };""")
        self.set_input("token", "t0ken-42")
        self.wait_for(lambda d: ["/v1/strategy", "Bearer t0ken-42"] in
                      d.execute_script("return window.__sent"), "a call with the token")
        self.driver.execute_script("window.__sent = [];")
        self.set_input("token", "")
        self.wait_for(lambda d: ["/v1/strategy", None] in
                      d.execute_script("return window.__sent"), "a call without it")
        self.assertNotIn("Bearer t0ken-42",
                         [a for _, a in self.driver.execute_script("return window.__sent")])
        self.assertEqual(self.console_errors(), [])

    def pursuer_from_table(self, i):
        row = self.by(f'#points tr[data-row="pursuers[{i}]"] input')
        return {"x": float(row[0].get_property("value")), "y": float(row[1].get_property("value"))}

    def test_h_evasion_generate_output_pastes_straight_in(self):
        self.open_page()
        generated = subprocess.run([CLI, "generate", "--n", "8", "--seed", "3"], check=True,
                                   capture_output=True, text=True).stdout
        box = self.driver.find_element(By.ID, "json")
        box.clear()
        self.driver.execute_script("arguments[0].value = arguments[1];", box, generated)
        self.driver.find_element(By.ID, "load-json").click()
        status, want = post(self.server, "/v1/strategy", json.loads(generated))
        self.assertEqual(status, 200, want)
        self.wait_for(lambda d: len(self.markers()) == 8 and self.total_text() not in ("", "–")
                      and math.isclose(float(self.total_text()), want["total_time"],
                                       rel_tol=1e-9), "the generated scenario is solved")
        self.assertEqual(self.exported_scenario()["evaders"], json.loads(generated)["evaders"])
        # Bad JSON: the import's own message, at the import box.
        self.driver.execute_script("arguments[0].value = '{\"evaders\": [';", box)
        self.driver.find_element(By.ID, "load-json").click()
        self.wait_for(lambda d: "not valid JSON" in self.by('[data-error-for="import"]')[0].text,
                      "the import error")
        self.assertEqual(len(self.markers()), 8, "a failed import keeps the scenario")
        self.assertEqual(self.console_errors(), [])


DRIVER = None


def main():
    global DRIVER
    if not os.path.exists(CHROMIUM) or not os.path.exists(CHROMEDRIVER):
        print(f"SKIP: Chromium cannot start: {CHROMIUM} or {CHROMEDRIVER} is missing "
              "(scripts/deps.sh installs chromium and chromium-driver)", file=sys.stderr)
        return SKIP
    profile = tempfile.mkdtemp(prefix="evasion-chromium-")
    try:
        try:
            DRIVER = start_chromium(profile)
        except WebDriverException as e:
            print(f"SKIP: Chromium cannot start on this machine: {e.msg}", file=sys.stderr)
            return SKIP
        try:
            result = unittest.main(exit=False, verbosity=2).result
        finally:
            DRIVER.quit()
        return 0 if result.wasSuccessful() else 1
    finally:
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
