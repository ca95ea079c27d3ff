"""Watchers the README test runs beside a documented command, each a process of its own
(run inside the test's network namespace): exit 0 when the documented result was seen.

    python watchers.py dashboard_drop   # the dashboard answers a dropped event with its reason
    python watchers.py greeter_ros1     # ROS 1: the controller enters the greeter's state
                                        # and leaves it, the greeting done

`watch_ros2.py` is the ROS 2 greeter's (it runs under `cyborg ros2 run`).
"""

from __future__ import annotations

import re
import sys
import time

DASHBOARD = "http://127.0.0.1:8765/"
UNTAKEN = "navigation_start_moving"
"""An event no state but navigation_planning takes: sent now, the controller drops it."""


def dashboard_drop() -> int:
    from playwright.sync_api import expect, sync_playwright

    from tests.tools.conftest import CHROMIUM

    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=CHROMIUM, headless=True, args=["--no-sandbox", "--disable-gpu"]
        )
        page = browser.new_page()
        page.goto(DASHBOARD)
        # locators, not wait_for_function: the page's CSP forbids evaluating strings
        expect(page.locator("#status")).to_have_text("live", timeout=30_000)
        expect(page.locator("#current-state")).not_to_have_text("", timeout=30_000)
        page.fill("#event-input", UNTAKEN)
        page.click("#event-form button")
        wanted = f"dropped: {UNTAKEN} is not valid in "
        expect(page.locator("#reply")).to_have_text(
            re.compile("^" + re.escape(wanted)), timeout=20_000
        )
        print("REPLY", page.text_content("#reply"), flush=True)
        browser.close()
    return 0


def greeter_ros1(timeout: float = 40.0) -> int:
    import rospy

    from cyborg.middleware.ros1.build.generated import use_generated_classes

    use_generated_classes()
    from cyborg_controller.msg import SystemState

    seen: list[str] = []
    rospy.init_node("readme_watcher", anonymous=True, disable_signals=True)
    sub = rospy.Subscriber(
        "/cyborg_controller/state_change",
        SystemState,
        lambda m: seen.append(f"{m.event} {m.from_system_state}->{m.to_system_state}"),
    )
    deadline = time.monotonic() + 10
    while sub.get_num_connections() == 0 and time.monotonic() < deadline:
        time.sleep(0.1)
    print("LISTENING", flush=True)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        entered = [s for s in seen if s.endswith("->greeter")]
        left = [s for s in seen if " greeter->" in s]
        if entered and left:  # the greeting done: the README's flow is complete
            print("ENTERED", entered[0], "LEFT", left[0], flush=True)
            return 0
        time.sleep(0.2)
    print("NOT ENTERED; state changes seen:", seen, flush=True)
    return 1


if __name__ == "__main__":
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
    sys.exit({"dashboard_drop": dashboard_drop, "greeter_ros1": greeter_ros1}[sys.argv[1]]())
