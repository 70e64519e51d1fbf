"""The console alone, with a test-side camera: the page says stale when frames stop (in
its own module: the graph of test_console.py has a simulator publishing frames)."""
import shutil
import time

import cv2
import numpy as np
from playwright.sync_api import sync_playwright
import pytest
from sensor_msgs.msg import CompressedImage

from ros_harness import NodeProcess, Probe, SENSOR

CHROMIUM = shutil.which('chromium')
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason='no chromium (scripts/setup.sh '
                                'installs it with apt)')


def wait_page(page, expression, timeout):
    page.wait_for_function(expression, timeout=timeout * 1000)


def test_the_page_says_stale_when_frames_stop(tmp_path):
    url_file = tmp_path / 'url'
    console = NodeProcess('teleop_operator', 'operator_console', {
        'port': 0, 'url_file': str(url_file), 'camera_stale': 0.5})
    probe = Probe('stale_probe')
    camera = probe.publisher('/camera/image_raw/compressed', CompressedImage, SENSOR)
    frame = CompressedImage(format='jpeg', data=cv2.imencode(
        '.jpg', np.full((48, 64, 3), 200, np.uint8))[1].tobytes())
    try:
        probe.wait_for(lambda: url_file.exists() and url_file.stat().st_size > 0, 30,
                       'the console address')
        probe.wait_matched(camera)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True)
            page = browser.new_page()
            page.goto(url_file.read_text().strip())
            page.wait_for_function('window.consoleStats.states > 0', timeout=30000)
            for _ in range(10):
                camera.publish(frame)
                time.sleep(0.1)
            wait_page(page, 'window.consoleStats.frames >= 3', 5)
            assert page.is_hidden('#stale')
            wait_page(page, "!document.getElementById('stale').hidden", 3)
            assert 'no frame for' in page.inner_text('#stale')
            camera.publish(frame)
            wait_page(page, "document.getElementById('stale').hidden", 3)
            browser.close()
    finally:
        console.stop()
        probe.close()
