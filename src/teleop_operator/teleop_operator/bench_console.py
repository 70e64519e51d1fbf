"""Console benchmark in a real browser (Debian's chromium driven by Playwright): key press ->
/teleop/cmd_vel, and camera capture stamp -> frame on screen, against a bare WebSocket
server in the same run (its page sends the key and draws the same frames, with no ROS and
no console in between).

The console node runs as its own process on wall-clock time; this process publishes JPEG
frames stamped with the wall clock at the camera's rate and listens on /teleop/cmd_vel.
A key latency runs from the ``keyboard.down`` call to the first forward command (or, for
the baseline, to the server receiving the key's message); a frame latency from its stamp
to the page's first animation frame after it was drawn. Run through
``scripts/bench_console.sh``.
"""
import argparse
import asyncio
import os
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import threading
import time

from aiohttp import web
from ament_index_python.packages import get_package_prefix
import cv2
from geometry_msgs.msg import Twist
import numpy as np
from playwright.sync_api import sync_playwright
import rclpy
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import CompressedImage
from teleop_common.cli import positive
from teleop_common.contract import topic_qos
from teleop_common.ros_convert import to_stamp

# The bare page: a key's message straight to the server, frames drawn as the console draws
# them (createImageBitmap, then the next animation frame), with the console's frame header.
BARE_PAGE = """<!DOCTYPE html><html><body><canvas id="c" width="640" height="480"></canvas>
<script>
window.shown = [];
const ws = new WebSocket(`ws://${location.host}/ws`);
ws.binaryType = 'arraybuffer';
window.addEventListener('keydown', (e) => { if (!e.repeat) ws.send('key'); });
ws.onmessage = (event) => {
  const stamp = new DataView(event.data, 0, 17).getFloat64(0, true);
  createImageBitmap(new Blob([event.data.slice(17)], {type: 'image/jpeg'})).then((bitmap) => {
    document.getElementById('c').getContext('2d').drawImage(bitmap, 0, 0);
    bitmap.close();
    requestAnimationFrame(() => window.shown.push([stamp,
      performance.timeOrigin + performance.now()]));
  });
};
</script></body></html>"""


def frames(count, seed=0):
    """JPEG frames about the size of the simulator's 640 x 480 camera images."""
    rng = np.random.default_rng(seed)
    base = cv2.GaussianBlur(rng.integers(0, 255, (480, 640, 3), dtype=np.uint8), (9, 9), 0)
    out = []
    for k in range(count):
        image = base.copy()
        cv2.putText(image, f'frame {k}', (40, 240), cv2.FONT_HERSHEY_SIMPLEX, 2, (255,) * 3, 3)
        out.append(cv2.imencode('.jpg', image, [cv2.IMWRITE_JPEG_QUALITY, 80])[1].tobytes())
    return out


class BareServer:
    """The baseline: aiohttp serving BARE_PAGE and a WebSocket, in a thread."""

    def __init__(self):
        self.keys = []
        self.loop = asyncio.new_event_loop()
        self.clients = set()
        self.port = None
        ready = threading.Event()
        threading.Thread(target=self._run, args=(ready,), daemon=True).start()
        ready.wait(10)

    def _run(self, ready):
        asyncio.set_event_loop(self.loop)
        app = web.Application()
        app.router.add_get('/', lambda _: web.Response(text=BARE_PAGE, content_type='text/html'))
        app.router.add_get('/ws', self._ws)
        runner = web.AppRunner(app, access_log=None, handle_signals=False)
        self.loop.run_until_complete(runner.setup())
        site = web.TCPSite(runner, '127.0.0.1', 0)
        self.loop.run_until_complete(site.start())
        self.port = runner.addresses[0][1]
        ready.set()
        self.loop.run_forever()

    async def _ws(self, request):
        ws = web.WebSocketResponse()
        await ws.prepare(request)
        self.clients.add(ws)
        async for _ in ws:
            self.keys.append(time.perf_counter())
        self.clients.discard(ws)
        return ws

    def send_frame(self, data):
        async def send():
            for ws in list(self.clients):
                await ws.send_bytes(data)
        asyncio.run_coroutine_threadsafe(send(), self.loop)


class RosSide:
    """Listens on /teleop/cmd_vel, publishes camera frames; in its own context."""

    def __init__(self):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node('bench_console', context=self.context)
        self.forward = []
        self.node.create_subscription(Twist, 'teleop/cmd_vel', self._on_cmd,
                                      topic_qos('teleop/cmd_vel'))
        self.camera = self.node.create_publisher(
            CompressedImage, 'camera/image_raw/compressed',
            topic_qos('camera/image_raw/compressed'))
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def _on_cmd(self, msg):
        if msg.linear.x > 0:
            self.forward.append(time.perf_counter())

    def send_frame(self, data):
        msg = CompressedImage(format='jpeg', data=data)
        msg.header.frame_id = 'camera'
        msg.header.stamp = to_stamp(time.time())
        self.camera.publish(msg)

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def key_latencies(page, arrivals, count):
    """Seconds from each key press to the first arrival after it."""
    out = []
    for _ in range(count):
        seen = len(arrivals)
        start = time.perf_counter()
        page.keyboard.down('w')
        deadline = start + 2.0
        while len(arrivals) == seen and time.perf_counter() < deadline:
            time.sleep(0.0005)
        if len(arrivals) > seen:
            out.append(arrivals[seen] - start)
        page.keyboard.up('w')
        time.sleep(0.08)
    return out


def frame_latencies(page, send, images, rate, shown):
    """Seconds from each frame's stamp to on screen, ``images`` sent at ``rate`` Hz."""
    page.evaluate(f'{shown}.length = 0')
    period = 1.0 / rate
    next_at = time.perf_counter()
    for data in images:
        send(data)
        next_at += period
        time.sleep(max(0.0, next_at - time.perf_counter()))
    time.sleep(0.5)
    return [shown_ms / 1000.0 - stamp for stamp, shown_ms in page.evaluate(shown)]


def row(name, values, base, target):
    ms, base_ms = np.asarray(values) * 1e3, np.asarray(base) * 1e3
    return (f'| {name} | {len(values)} | {np.median(ms):.1f} | {np.percentile(ms, 99):.1f} | '
            f'{np.median(base_ms):.1f} | {np.percentile(base_ms, 99):.1f} | {target} |')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--keys', type=positive(int), default=200, help='key presses per path')
    parser.add_argument('--frames', type=positive(int), default=200, help='camera frames per path')
    parser.add_argument('--rate', type=positive(float), default=10.0, help='camera rate (Hz)')
    args = parser.parse_args(argv)
    chromium = shutil.which('chromium')
    if chromium is None:
        print('bench_console: no chromium (scripts/setup.sh installs it)', file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix='bench-console-') as folder:
        return _bench(args, chromium, os.path.join(folder, 'url'))


def _bench(args, chromium, url_file):
    exe = os.path.join(get_package_prefix('teleop_operator'), 'lib', 'teleop_operator',
                       'operator_console')
    console = subprocess.Popen([exe, '--ros-args', '-p', 'port:=0', '-p',
                                f'url_file:={url_file}'],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ros, bare = RosSide(), BareServer()
    images = frames(args.frames)
    try:
        deadline = time.monotonic() + 30
        while not (os.path.exists(url_file) and os.path.getsize(url_file)):
            if time.monotonic() > deadline or console.poll() is not None:
                raise RuntimeError('the console did not start')
            time.sleep(0.1)
        with open(url_file, encoding='utf-8') as handle:
            url = handle.read().strip()
        print(f'{args.keys} key presses and {args.frames} camera frames ({args.rate:g} Hz, '
              f'{statistics.median(map(len, images)) / 1024:.0f} KiB JPEG) per path, headless '
              f'{os.path.basename(chromium)}', flush=True)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=chromium, headless=True)
            page = browser.new_page()
            page.goto(url)
            page.wait_for_function('window.consoleStats.states > 0', timeout=30000)
            while ros.camera.get_subscription_count() == 0:
                time.sleep(0.05)
            bare_page = browser.new_page()
            bare_page.goto(f'http://127.0.0.1:{bare.port}/')
            bare_page.wait_for_function('window.shown !== undefined')
            while not bare.clients:
                time.sleep(0.05)
            key_base = key_latencies(bare_page, bare.keys, args.keys)
            key_console = key_latencies(page, ros.forward, args.keys)
            frame_base = frame_latencies(bare_page, lambda d: bare.send_frame(
                struct.pack('<ddB', time.time(), 0.0, 0) + d), images, args.rate, 'window.shown')
            frame_console = frame_latencies(page, ros.send_frame, images, args.rate,
                                            'window.consoleStats.shown')
            browser.close()
    finally:
        ros.close()
        console.send_signal(subprocess.signal.SIGINT)
        console.wait(timeout=10)
    print()
    print('| path | samples | median (ms) | p99 (ms) | bare WebSocket median (ms) | '
          'bare p99 (ms) | target |')
    print('|---|---:|---:|---:|---:|---:|---|')
    print(row('key press -> /teleop/cmd_vel (console) / -> server (bare)', key_console,
              key_base, 'p50 <= 20, p99 <= 50'))
    print(row(f'camera stamp -> on screen at {args.rate:g} Hz', frame_console, frame_base,
              'p50 <= 150'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
