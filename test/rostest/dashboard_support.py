"""What the dashboard's browser tests share: Debian's chromium driven by Playwright (never a browser of
Playwright's own download), headless, with a fresh profile; the dashboard's address from its ~url param;
page conditions waited for with the test's own (wall-clock) patience, generous for a loaded machine.
"""
import asyncio
import json
import os
import threading

import rospy
import tornado.httpclient
import tornado.websocket

from rostest_support import wait_until
from tutorial_controller.lab.dashboard_bench import HeadlessChromium

CHECKOUT = os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..')
# the screenshots go to output/images; DASHBOARD_SCREENSHOTS=docs/images (the README's) renews those
IMAGES = os.path.join(CHECKOUT, os.environ.get('DASHBOARD_SCREENSHOTS', os.path.join('output', 'images')))
PATIENCE_MS = 60000   # for one page condition


class Browser(object):
    """One headless chromium (``dashboard_bench.HeadlessChromium``: Debian's, a fresh profile); ``page()``
    opens a tab on the dashboard and waits until it is connected."""

    def __init__(self):
        self._chromium = HeadlessChromium()
        self.context = self._chromium.context
        self.context.set_default_timeout(PATIENCE_MS)
        self.errors = []

    def page(self, url):
        page = self.context.new_page()
        page.on('pageerror', lambda error: self.errors.append(str(error)))
        page.goto(url)
        page.wait_for_selector('#conn.connected')
        return page

    def close(self):
        self._chromium.close()


def dashboard_url(param='/dashboard/url', timeout=60.0):
    """The address the dashboard serves (it sets ~url once it listens)."""
    if not wait_until(lambda: rospy.has_param(param), timeout, 0.1):
        raise RuntimeError('the dashboard never set %s' % param)
    return rospy.get_param(param)


def screenshot(page, name):
    """<name> in IMAGES: output/images of the checkout, or $DASHBOARD_SCREENSHOTS (relative to it)."""
    os.makedirs(IMAGES, exist_ok=True)
    page.screenshot(path=os.path.join(IMAGES, name), full_page=True)


def wait_for(page, script, arg=None, timeout_ms=PATIENCE_MS):
    """Waits until the page's JavaScript ``script`` (a function of ``arg``) returns a true value."""
    page.wait_for_function(script, arg=arg, timeout=timeout_ms)


GOAL_STATE = '''([target, state, text]) => [...document.querySelectorAll('#goals tr')].some((row) =>
    row.cells[0].textContent === target && row.cells[1].textContent === state &&
    row.cells[2].textContent.includes(text))'''


def socket_outcome(url, origin):
    """'open' (the hello came) or the HTTP status that refused a WebSocket to ``url`` sent with ``origin``
    as its Origin header (what a browser sends for a page of that origin)."""
    async def attempt():
        request = tornado.httpclient.HTTPRequest(url, headers={'Origin': origin})
        try:
            ws = await tornado.websocket.websocket_connect(request)
        except tornado.httpclient.HTTPClientError as error:
            return error.code
        hello = json.loads(await ws.read_message())
        ws.close()
        return 'open' if hello['type'] == 'hello' else hello
    # on a thread of its own: Playwright's sync API holds an event loop on this one
    outcome = []
    thread = threading.Thread(target=lambda: outcome.append(asyncio.run(asyncio.wait_for(attempt(), 30))))
    thread.start()
    thread.join(40)
    return outcome[0] if outcome else 'no answer'
