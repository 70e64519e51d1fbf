"""The operator console in a real browser (Debian's chromium, driven by Playwright) against
the real console node, simulator and intent filter over DDS."""
import asyncio
import concurrent.futures
import json
import math
import os
import shutil
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request

import aiohttp
from geometry_msgs.msg import PointStamped, Pose, PoseArray, Twist
from playwright.sync_api import sync_playwright
import pytest
from std_msgs.msg import Int8

from ros_harness import LATCHED, NodeProcess, Probe, RELIABLE, WORKSPACE

SCENARIO = os.path.join(WORKSPACE, 'config', 'scenarios', 's1b.yaml')
CHROMIUM = shutil.which('chromium')

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason='no chromium (scripts/setup.sh '
                                'installs it with apt)')


@pytest.fixture(scope='module')
def graph():
    url_file = tempfile.NamedTemporaryFile('w+', suffix='.url', delete=False).name
    os.unlink(url_file)
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': SCENARIO,
                                                  'real_time_factor': 1.0})
    intent = NodeProcess('intent_inference', 'intent_filter', {'scenario': SCENARIO,
                                                               'use_sim_time': True})
    console = NodeProcess('teleop_operator', 'operator_console', {
        'use_sim_time': True, 'port': 0, 'url_file': url_file})
    probe = Probe('console_probe')
    topics = {'cmd': probe.subscribe('/teleop/cmd_vel', Twist, RELIABLE),
              'click': probe.subscribe('/clicked_point', PointStamped, RELIABLE),
              'loa': probe.subscribe('/mi/loa_request', Int8, RELIABLE),
              'goals': probe.subscribe('/intent/goals', PoseArray, LATCHED)}
    try:
        probe.wait_for(lambda: os.path.exists(url_file) and os.path.getsize(url_file) > 0, 30,
                       'the console address')
        with open(url_file, encoding='utf-8') as handle:
            url = handle.read().strip()
        probe.wait_for(lambda: len(topics['goals']) > 0, 60, 'the goals')
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True)
            yield {'url': url, 'probe': probe, 'browser': browser, 'console': console,
                   **topics}
            browser.close()
    finally:
        for proc in (console, intent, sim):
            proc.stop()
        probe.close()
        if os.path.exists(url_file):
            os.unlink(url_file)


def open_page(graph, role='driving', viewport=(1400, 850)):
    """A new page, once it shows `role` (a page closed just before may hold the drive until
    the server notices it left)."""
    page = graph['browser'].new_page(viewport={'width': viewport[0], 'height': viewport[1]})
    page.goto(graph['url'])
    page.wait_for_function('window.consoleView && window.consoleView.ready()', timeout=30000)
    page.wait_for_function(f"document.getElementById('role').innerText.includes('{role}')",
                           timeout=10000)
    return page


def wait_page(page, expression, timeout=10.0):
    page.wait_for_function(expression, timeout=timeout * 1000)


def status(url):
    try:
        with urllib.request.urlopen(url, timeout=10) as response:
            return response.status
    except urllib.error.HTTPError as err:
        return err.code


def run_async(coroutine):
    """asyncio.run in a thread of its own: Playwright's sync API owns this thread's loop."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        return pool.submit(asyncio.run, coroutine).result(timeout=60)


def websocket(graph, origin=None, token=True):
    """(base, ws url, headers) for a client outside the browser."""
    parts = urllib.parse.urlsplit(graph['url'])
    query = parts.query if token else ''
    headers = {'Origin': origin or f'http://{parts.netloc}'}
    return f'ws://{parts.netloc}/ws?{query}', headers


def test_without_the_token_the_page_and_the_socket_answer_403(graph):
    base = graph['url'].split('?')[0]
    assert status(graph['url']) == 200
    assert status(base) == 403
    assert status(base + '?token=wrong') == 403
    assert status(base + 'static/console.js') == 403
    assert status(base.replace('/?', '/') + 'ws') == 403


def test_the_camera_image_updates(graph):
    page = open_page(graph)
    try:
        wait_page(page, 'window.consoleStats.frames >= 3', 20)
        first = page.evaluate('window.consoleStats.frames')
        wait_page(page, f'window.consoleStats.frames >= {first + 5}', 10)
        age = page.inner_text('#frame-age')
        assert age.startswith('frame age') and page.is_hidden('#stale')
        # The camera canvas shows an image, not the empty black box.
        pixels = page.evaluate("""() => { const c = document.getElementById('camera');
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            let lit = 0; for (let i = 0; i < d.length; i += 4) lit += d[i] + d[i+1] + d[i+2] > 60;
            return lit / (d.length / 4); }""")
        assert pixels > 0.5
    finally:
        page.close()


def forward(msg):
    return msg.linear.x > 0.0


def assert_quiet(cmd, seconds, why='commands kept coming'):
    """No command at all for ``seconds``: after its zero the console says nothing."""
    count = len(cmd)
    time.sleep(seconds)
    assert len(cmd) == count, why


def test_holding_w_drives_and_release_stops_at_once(graph):
    probe, cmd = graph['probe'], graph['cmd']
    page = open_page(graph)
    try:
        start = len(cmd)
        page.keyboard.down('w')
        probe.wait_for(lambda: any(forward(m) for m in cmd.messages[start:]), 5, 'forward')
        time.sleep(2.0)
        page.keyboard.up('w')
        released = time.monotonic()
        probe.wait_for(lambda: cmd.last.linear.x == 0.0, 2, 'a zero on release')
        zero_at = max(a for a, m in zip(cmd.arrivals, cmd.messages) if m.linear.x == 0.0)
        window = [a for a, m in zip(cmd.arrivals[start:], cmd.messages[start:])
                  if forward(m) and released - 1.5 <= a < released - 0.5]
        assert len(window) >= 15, f'{len(window)} forward commands in the held second'
        # At once: well before a staleness timeout (0.5 s) could have stopped it. The bound
        # is loose on purpose (a loaded machine delays the event); latency is benchmarked
        # (scripts/bench_console.sh), not asserted in a test.
        assert zero_at - released <= 0.3, f'zero {1000 * (zero_at - released):.0f} ms after'
        assert_quiet(cmd, 0.6, 'commands kept coming after the release')
    finally:
        page.close()


def test_the_page_starts_at_the_speed_the_mi_is_built_for(graph):
    probe, cmd = graph['probe'], graph['cmd']
    page = open_page(graph)
    try:
        assert page.inner_text('#speed-text') == '0.40 m/s'
        start = len(cmd)
        page.keyboard.down('w')
        probe.wait_for(lambda: any(forward(m) for m in cmd.messages[start:]), 5, 'forward')
        page.keyboard.up('w')
        probe.wait_for(lambda: cmd.last.linear.x == 0.0, 2, 'a zero on release')
        assert {m.linear.x for m in cmd.messages[start:] if forward(m)} == {0.4}
    finally:
        page.close()


def test_closing_the_page_with_w_held_gives_a_zero_then_nothing(graph):
    probe, cmd = graph['probe'], graph['cmd']
    page = open_page(graph)
    start = len(cmd)
    page.keyboard.down('w')
    probe.wait_for(lambda: sum(forward(m) for m in cmd.messages[start:]) >= 5, 5, 'driving')
    page.close()
    probe.wait_for(lambda: cmd.last.linear.x == 0.0, 2, 'a zero when the page closed')
    assert_quiet(cmd, 0.8)


def test_leaving_the_window_with_w_held_stops_the_robot(graph):
    probe, cmd = graph['probe'], graph['cmd']
    page = open_page(graph)
    try:
        start = len(cmd)
        page.keyboard.down('w')
        probe.wait_for(lambda: sum(forward(m) for m in cmd.messages[start:]) >= 3, 5, 'driving')
        page.evaluate("window.dispatchEvent(new Event('blur'))")
        probe.wait_for(lambda: cmd.last.linear.x == 0.0, 1, 'a zero on blur')
        assert_quiet(cmd, 0.5)
        page.keyboard.up('w')
    finally:
        page.close()


def test_a_gamepad_stick_drives_and_centring_it_stops(graph):
    probe, cmd = graph['probe'], graph['cmd']
    page = graph['browser'].new_page()
    # A gamepad as the Gamepad API reports it: the left stick pushed forward and to the left.
    page.add_init_script('''window.fakePad = {axes: [0, 0, 0, 0], buttons: [{pressed: false}]};
        navigator.getGamepads = () => [window.fakePad];''')
    page.goto(graph['url'])
    page.wait_for_function('window.consoleView && window.consoleView.ready()', timeout=30000)
    try:
        start = len(cmd)
        page.evaluate('window.fakePad.axes = [-0.5, -1, 0, 0]')
        probe.wait_for(lambda: sum(forward(m) for m in cmd.messages[start:]) >= 5, 5, 'driving')
        assert cmd.last.angular.z > 0                     # stick left: turn left
        page.evaluate('window.fakePad.axes = [0.05, -0.1, 0, 0]')    # inside the dead zone
        probe.wait_for(lambda: cmd.last.linear.x == 0.0, 1, 'a zero with the stick centred')
        assert_quiet(cmd, 0.5)
    finally:
        page.close()


async def until_driving(ws, timeout=10.0):
    """Wait for this socket's role to be 'driver': a page closed just before may not have
    been noticed yet by the server, and until then this socket only views."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        msg = await ws.receive(timeout=deadline - time.monotonic())
        if msg.type == aiohttp.WSMsgType.TEXT:
            data = json.loads(msg.data)
            if data.get('type') == 'hello' and data.get('role') == 'driver':
                return
    raise AssertionError('the raw client was never given the drive')


def test_a_page_that_goes_quiet_is_stopped_by_the_deadman(graph):
    cmd = graph['cmd']
    url, headers = websocket(graph)

    async def drive_then_hang():
        async with aiohttp.ClientSession() as session:
            async with session.ws_connect(url, headers=headers) as ws:
                await until_driving(ws)
                await ws.send_str(json.dumps({'type': 'drive', 'linear': 0.5, 'angular': 0}))
                sent = time.monotonic()
                await asyncio.sleep(1.0)          # open, but no heartbeat
                return sent

    start = len(cmd)
    sent = run_async(drive_then_hang())
    graph['probe'].wait_for(lambda: any(m.linear.x == 0.0 for m in cmd.messages[start:]), 5,
                            'the deadman zero')
    moving = [a for a, m in zip(cmd.arrivals[start:], cmd.messages[start:]) if forward(m)]
    zeros = [a for a, m in zip(cmd.arrivals[start:], cmd.messages[start:])
             if m.linear.x == 0.0]
    assert moving and zeros, 'the hanging client neither drove nor was stopped'
    assert 0.25 <= zeros[0] - sent <= 0.6, f'zero {zeros[0] - sent:.2f} s after the last word'
    assert max(moving) < zeros[0]


def test_a_click_on_a_goal_publishes_that_goal(graph):
    probe, clicks = graph['probe'], graph['click']
    goals = [(p.position.x, p.position.y) for p in graph['goals'].last.poses]
    page = open_page(graph)
    try:
        for gx, gy in (goals[0], goals[-1]):
            x, y = page.evaluate(f'window.consoleView.clientOf({gx}, {gy})')
            count = len(clicks)
            page.mouse.click(x + 3, y + 2)        # a person clicks near the disc's centre
            probe.wait_for(lambda: len(clicks) > count, 5, 'a click')
            point = clicks.last.point
            assert math.hypot(point.x - gx, point.y - gy) <= 0.2
            assert clicks.last.header.frame_id == 'map'
        # Off any goal, the click is where the person clicked, not snapped to a goal.
        mid = ((goals[0][0] + goals[-1][0]) / 2, (goals[0][1] + goals[-1][1]) / 2 - 2.0)
        x, y = page.evaluate(f'window.consoleView.clientOf({mid[0]}, {mid[1]})')
        count = len(clicks)
        page.mouse.click(x, y)
        probe.wait_for(lambda: len(clicks) > count, 5, 'a click on the floor')
        point = clicks.last.point
        assert math.hypot(point.x - mid[0], point.y - mid[1]) <= 0.2
        assert min(math.hypot(point.x - gx, point.y - gy) for gx, gy in goals) > 1.0
    finally:
        page.close()


def test_an_loa_button_publishes_the_request(graph):
    probe, requests = graph['probe'], graph['loa']
    page = open_page(graph)
    try:
        for button, level in (('#loa-2', 2), ('#loa-0', 0), ('#loa-1', 1)):
            count = len(requests)
            page.click(button)
            probe.wait_for(lambda: len(requests) > count, 5, f'LOA request {level}')
            assert requests.last.data == level
    finally:
        page.close()


def test_a_cross_origin_socket_is_refused(graph):
    url, evil = websocket(graph, origin='http://evil.example')
    _, good = websocket(graph)

    async def connect(headers, target=url):
        async with aiohttp.ClientSession() as session:
            try:
                async with session.ws_connect(target, headers=headers):
                    return 101
            except aiohttp.WSServerHandshakeError as err:
                return err.status

    assert run_async(connect(evil)) == 403
    assert run_async(connect({})) == 403                      # no Origin at all
    assert run_async(connect(good, websocket(graph, token=False)[0])) == 403
    assert run_async(connect(good)) == 101


def test_malformed_messages_are_counted_and_change_nothing(graph):
    cmd, clicks, requests = graph['cmd'], graph['click'], graph['loa']
    url, headers = websocket(graph)
    bad = ['not json', '[]', '{"type": "drive", "linear": 9, "angular": 0}',
           '{"type": "drive", "linear": NaN, "angular": 0}', '{"type": "loa", "loa": 7}',
           '{"type": "click", "x": "here", "y": 0}', '{"type": "teleport"}',
           json.dumps({'type': 'stop', 'pad': 'x' * 2000})]

    async def session_with(messages):
        async with aiohttp.ClientSession() as session:
            async with session.ws_connect(url, headers=headers) as ws:
                async def state():
                    while True:
                        msg = await ws.receive(timeout=5)
                        if msg.type == aiohttp.WSMsgType.TEXT and \
                                json.loads(msg.data)['type'] == 'state':
                            return json.loads(msg.data)
                before = (await state())['dropped']
                for text in messages:
                    await ws.send_str(text)
                await ws.send_bytes(b'\x00binary')
                # States queue up on the socket and the first one read may be older than
                # the last message sent: read on until the count is reached, then a second
                # more to see that it stays there.
                seen, settle = [], None
                deadline = time.monotonic() + 10.0
                while time.monotonic() < min(deadline, settle or deadline):
                    seen.append((await state())['dropped'] - before)
                    if settle is None and seen[-1] >= expected:
                        settle = time.monotonic() + 1.0
                return seen

    counts = (len(cmd), len(clicks), len(requests))
    expected = len(bad) + 1
    seen = run_async(session_with(bad))
    assert seen[-1] == max(seen) == expected, f'dropped counts after the bad ones: {seen}'
    assert (len(cmd), len(clicks), len(requests)) == counts
    assert 'sent a bad message' in graph['console'].output()


def test_a_second_page_views_while_the_first_drives(graph):
    probe, cmd = graph['probe'], graph['cmd']
    driver = open_page(graph)
    viewer = open_page(graph, role='viewing')
    try:
        assert 'driving' in driver.inner_text('#role')
        assert 'viewing' in viewer.inner_text('#role')
        start = len(cmd)
        viewer.keyboard.down('w')
        time.sleep(0.5)
        viewer.keyboard.up('w')
        assert len(cmd) == start, 'a viewing page drove the robot'
        driver.close()
        wait_page(viewer, "document.getElementById('role').textContent === 'driving'", 5)
        viewer.keyboard.down('w')
        probe.wait_for(lambda: any(forward(m) for m in cmd.messages[start:]), 5, 'takeover')
        viewer.keyboard.up('w')
        probe.wait_for(lambda: cmd.last.linear.x == 0.0, 2, 'a zero')
    finally:
        viewer.close()
        if not driver.is_closed():
            driver.close()


def test_many_goals_scroll_in_their_panel_and_the_page_stays_whole(graph):
    # Last in the module: it replaces the scenario's goals (named G1... from here on).
    publisher = graph['probe'].publisher('/intent/set_goals', PoseArray)
    graph['probe'].wait_matched(publisher)
    goals = PoseArray()
    goals.header.frame_id = 'map'
    for k in range(24):
        pose = Pose()
        pose.position.x, pose.position.y = -6.0 + (k % 8) * 1.7, -3.0 + (k // 8) * 2.5
        pose.orientation.w = 1.0
        goals.poses.append(pose)
    publisher.publish(goals)
    page = open_page(graph, viewport=(1024, 700))
    try:
        wait_page(page, "document.querySelectorAll('#bars .bar').length === 24", 30)
        layout = page.evaluate("""() => {
            const bars = document.getElementById('bars');
            const help = document.getElementById('help').getBoundingClientRect();
            bars.scrollTop = bars.scrollHeight;
            const box = bars.getBoundingClientRect();
            const last = bars.lastElementChild.getBoundingClientRect();
            return {page: document.documentElement.scrollHeight, view: window.innerHeight,
                    help: help.bottom, scrolls: bars.scrollHeight > bars.clientHeight,
                    lastInside: last.top >= box.top - 1 && last.bottom <= box.bottom + 1};
        }""")
        page.screenshot(path=os.path.join(tempfile.gettempdir(), 'console_24_goals.png'))
    finally:
        page.close()
    assert layout['page'] <= layout['view'], layout          # nothing below the fold
    assert layout['help'] <= layout['view'], layout          # the keys stay in sight
    assert layout['scrolls'] and layout['lastInside'], layout


def test_a_non_loopback_address_needs_allow_remote():
    refused = NodeProcess('teleop_operator', 'operator_console', {'host': '0.0.0.0', 'port': 0})
    assert refused.wait(timeout=30) == 1
    assert 'allow_remote' in refused.output()


def test_a_start_speed_above_the_top_speed_is_refused():
    refused = NodeProcess('teleop_operator', 'operator_console', {'port': 0, 'max_linear': 0.5,
                                                                  'start_linear': 0.6})
    assert refused.wait(timeout=30) == 1
    assert "parameter 'start_linear': 0.6 m/s is above max_linear" in refused.output()
