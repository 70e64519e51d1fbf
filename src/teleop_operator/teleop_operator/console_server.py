"""The console's HTTP and WebSocket server (aiohttp), on an event loop in its own thread.

It serves the page and its modules from a directory, checks the token, the Origin and the
Host of every request, validates client messages, and keeps one sender per client: state
and camera frames are latest-wins (a slow browser gets fewer frames, never a growing
queue), the map and role messages are always delivered. No ROS here: the node gives it a
handler and calls :meth:`ConsoleServer.post_state` / :meth:`post_frame` from its thread.
"""
import asyncio
import itertools
import json
import os
import socket
import threading

from aiohttp import web, WSMsgType

from .console_core import allowed_origins, ClientMessageError, MAX_MESSAGE_BYTES, \
    parse_client_message, token_matches

COOKIE = 'console_token'
# Larger client frames close the connection; anything above MAX_MESSAGE_BYTES is counted.
_MAX_FRAME = 64 * 1024
_TYPES = {'.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css',
          '.png': 'image/png', '.svg': 'image/svg+xml'}


class _Client:
    def __init__(self, client_id, ws):
        self.id = client_id
        self.ws = ws
        self.queue = []            # must-deliver JSON messages, in order
        self.state = None          # latest state text
        self.frame = None          # latest camera frame bytes
        self.wake = asyncio.Event()


class ConsoleServer:
    """Serves ``web_dir`` at ``/`` and a WebSocket at ``/ws`` on ``host:port`` (0: any port).

    ``handler`` gets ``on_open(client_id) -> [messages]``, ``on_message(client_id, msg)``
    (validated, see :func:`parse_client_message`), ``on_bad(client_id, reason, detail)`` and
    ``on_close(client_id)``, all called on the server's thread.
    """

    def __init__(self, host, port, token, web_dir, handler):
        if not os.path.isfile(os.path.join(web_dir, 'index.html')):
            raise ValueError(f'console: no index.html in {web_dir}')
        self.host = host
        self.token = token
        self.web_dir = web_dir
        self.handler = handler
        self._files = set(os.listdir(web_dir))
        self._clients = {}
        self._ids = itertools.count(1)
        self._sock = socket.socket(socket.AF_INET6 if ':' in host else socket.AF_INET)
        self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self._sock.bind((host, port))
        except OSError as exc:
            self._sock.close()
            raise ValueError(f'console: cannot listen on {host}:{port}: {exc}') from None
        self.port = self._sock.getsockname()[1]
        self._hosts, self._origins = allowed_origins(host, self.port)
        self._loop = asyncio.new_event_loop()
        self._runner = None
        self._thread = threading.Thread(target=self._run, name='console-http', daemon=True)
        self._started = threading.Event()
        self._error = None

    @property
    def url(self):
        host = f'[{self.host}]' if ':' in self.host else self.host
        return f'http://{host}:{self.port}/?token={self.token}'

    def start(self):
        self._thread.start()
        self._started.wait(10.0)
        if self._error is not None:
            raise ValueError(f'console: server failed to start: {self._error}')

    def close(self):
        if not self._thread.is_alive():
            return
        future = asyncio.run_coroutine_threadsafe(self._shutdown(), self._loop)
        try:
            future.result(5.0)
        finally:
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(5.0)

    # Called from other threads -------------------------------------------------------

    def post_state(self, state):
        """Send ``state`` (a dict) to every client, replacing one not yet sent."""
        text = json.dumps(state, separators=(',', ':'))
        self._loop.call_soon_threadsafe(self._set_latest, 'state', text)

    def post_frame(self, frame):
        self._loop.call_soon_threadsafe(self._set_latest, 'frame', frame)

    def post(self, message, client_id=None):
        """Deliver ``message`` to one client (or all): never dropped for a newer one."""
        self._loop.call_soon_threadsafe(self._enqueue, message, client_id)

    @property
    def client_count(self):
        return len(self._clients)

    # On the server's loop ------------------------------------------------------------

    def _run(self):
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self._setup())
        except Exception as exc:     # reported to start(), which raises it
            self._error = exc
            self._started.set()
            return
        self._started.set()
        self._loop.run_forever()
        self._loop.close()

    async def _setup(self):
        app = web.Application(client_max_size=MAX_MESSAGE_BYTES * 4)
        app.router.add_get('/', self._index)
        app.router.add_get('/ws', self._websocket)
        app.router.add_get('/static/{name}', self._static)
        self._runner = web.AppRunner(app, access_log=None, handle_signals=False)
        await self._runner.setup()
        await web.SockSite(self._runner, self._sock).start()

    async def _shutdown(self):
        for client in list(self._clients.values()):
            await client.ws.close()
        if self._runner is not None:
            await self._runner.cleanup()

    @staticmethod
    def _forbidden(why):
        raise web.HTTPForbidden(text=f'403 Forbidden: {why}\n')

    def _check_host(self, request):
        if request.host not in self._hosts:
            self._forbidden(f'this console does not answer to host {request.host!r}')

    async def _index(self, request):
        self._check_host(request)
        if not token_matches(request.query.get('token'), self.token):
            self._forbidden('open the address with ?token= that the console logged')
        response = web.FileResponse(os.path.join(self.web_dir, 'index.html'),
                                    headers={'Cache-Control': 'no-store'})
        response.set_cookie(COOKIE, self.token, httponly=True, samesite='Strict')
        return response

    async def _static(self, request):
        self._check_host(request)
        given = request.cookies.get(COOKIE, request.query.get('token'))
        if not token_matches(given, self.token):
            self._forbidden('no console token')
        name = request.match_info['name']
        if name not in self._files:
            raise web.HTTPNotFound()
        kind = _TYPES.get(os.path.splitext(name)[1], 'application/octet-stream')
        return web.FileResponse(os.path.join(self.web_dir, name),
                                headers={'Content-Type': kind, 'Cache-Control': 'no-store'})

    async def _websocket(self, request):
        self._check_host(request)
        if not token_matches(request.query.get('token'), self.token):
            self._forbidden('no console token')
        origin = request.headers.get('Origin')
        if origin not in self._origins:
            self._forbidden(f'origin {origin!r} may not connect')
        ws = web.WebSocketResponse(max_msg_size=_MAX_FRAME, heartbeat=None)
        await ws.prepare(request)
        client = _Client(next(self._ids), ws)
        self._clients[client.id] = client
        client.queue.extend(self.handler.on_open(client.id))
        sender = asyncio.ensure_future(self._send_loop(client))
        client.wake.set()
        try:
            async for msg in ws:
                if msg.type == WSMsgType.TEXT:
                    try:
                        parsed = parse_client_message(msg.data)
                    except ClientMessageError as exc:
                        self.handler.on_bad(client.id, exc.reason, str(exc))
                        continue
                    self.handler.on_message(client.id, parsed)
                elif msg.type == WSMsgType.BINARY:
                    self.handler.on_bad(client.id, 'not_text', 'binary message')
                elif msg.type == WSMsgType.ERROR:
                    self.handler.on_bad(client.id, 'too_large', str(ws.exception()))
        finally:
            del self._clients[client.id]
            sender.cancel()
            self.handler.on_close(client.id)
        return ws

    def _set_latest(self, slot, value):
        for client in self._clients.values():
            setattr(client, slot, value)
            client.wake.set()

    def _enqueue(self, message, client_id):
        targets = self._clients.values() if client_id is None else \
            [c for c in self._clients.values() if c.id == client_id]
        for client in targets:
            client.queue.append(message)
            client.wake.set()

    async def _send_loop(self, client):
        ws = client.ws
        try:
            while not ws.closed:
                await client.wake.wait()
                client.wake.clear()
                while client.queue:
                    await ws.send_str(json.dumps(client.queue.pop(0), separators=(',', ':')))
                if client.state is not None:
                    state, client.state = client.state, None
                    await ws.send_str(state)
                if client.frame is not None:
                    frame, client.frame = client.frame, None
                    await ws.send_bytes(frame)
        except (ConnectionError, RuntimeError):
            pass     # the client went away; the receive loop sees it and cleans up
