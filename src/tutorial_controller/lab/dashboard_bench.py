"""What the dashboard costs, as figures for ``bench`` (not a timed test): the dashboard node's
CPU at the servo's 100 Hz with no page open, with one headless browser on the page, and with none again;
TutorialServer's command period and CPU in the same three windows, side by side, so that the page's effect
on the controller is a difference measured in one run. Also the frames and points a second the page got.

The browser is Debian's chromium driven by Playwright (``HeadlessChromium``; the browser tests use it too),
never a browser of Playwright's own download.
"""
import os
import shutil
import tempfile
import time

from tutorial_controller.lab import processes

CHROMIUM = '/usr/bin/chromium'
CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
                 '--disable-sync', '--no-first-run', '--disable-quic']
WINDOW_SECONDS = 30.0   # each of the three measuring windows


class HeadlessChromium(object):
    """Debian's chromium, headless, with a fresh profile (removed on close); ``.context`` opens pages."""

    def __init__(self, viewport=None):
        os.environ.setdefault('PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD', '1')   # never fetch a browser
        from playwright.sync_api import sync_playwright
        self._profile = tempfile.mkdtemp(prefix='dashboard_chromium_profile_')
        self._playwright = sync_playwright().start()
        try:
            self.context = self._playwright.chromium.launch_persistent_context(
                self._profile, executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS,
                viewport=viewport or {'width': 1280, 'height': 900})
        except Exception:
            self._playwright.stop()
            shutil.rmtree(self._profile, ignore_errors=True)
            raise

    def close(self):
        try:
            self.context.close()
            self._playwright.stop()
        finally:
            shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _window(seconds, dashboard, server, commands, feedback, bench):
    """CPU (% of a core) of both nodes and the server's command periods over ``seconds`` of wall time."""
    start, dash0, server0 = time.perf_counter(), dashboard.cpu_times(), server.cpu_times()
    time.sleep(seconds)
    end, dash1, server1 = time.perf_counter(), dashboard.cpu_times(), server.cpu_times()
    wall = end - start

    def cpu(a, b):
        return round(100.0 * (b.user + b.system - a.user - a.system) / wall, 2)
    arrivals = [t for t, _ in commands.since(start) if t <= end]
    stamps = [stamp for t, stamp in feedback.since(start) if t <= end]
    periods = [b - a for a, b in zip(arrivals, arrivals[1:])]
    stamped = [b - a for a, b in zip(stamps, stamps[1:]) if b - a >= 0.005]
    return {'seconds': round(wall, 1), 'dashboard_cpu_percent_of_a_core': cpu(dash0, dash1),
            'server_cpu_percent_of_a_core': cpu(server0, server1),
            'server_achieved_rate_hz': round(len(arrivals) / wall, 2),
            'server_command_period': bench.summary_ms(periods) if periods else None,
            'server_stamped_period': bench.summary_ms(stamped) if stamped else None}


def dashboard_cost(seconds=WINDOW_SECONDS):
    """The dashboard node's CPU at the servo's 100 Hz (tutorial.launch dashboard:=true, wall time, a goal
    running) with no page, one headless chromium on the servo page, none again; TutorialServer's command
    period and CPU in the same windows; frames and points a second the page received."""
    import rospy
    from std_msgs.msg import Float64
    from tutorial_controller.lab import servo_bench as bench
    with processes.Running(processes.start_launch('tutorial.launch', use_sim_time='false',
                                                          dashboard='true', port='0')):
        cmd_pos = rospy.Publisher('/cmd_pos', Float64, queue_size=10)
        commands = bench.Arrivals('/motor/servo', Float64)
        feedback = bench.Arrivals('/pid_control/feedback', rospy.AnyMsg, bench.feedback_stamp)
        try:
            if not processes.wait_until(lambda: cmd_pos.get_num_connections() > 0, 60.0):
                raise RuntimeError('no client on /cmd_pos')
            if not processes.wait_until(lambda: rospy.has_param('/dashboard/url'), 60.0):
                raise RuntimeError('the dashboard never listened')
            url = rospy.get_param('/dashboard/url')
            dashboard, server = bench.node_process('/dashboard'), bench.node_process('/TutorialServer')
            cmd_pos.publish(Float64(1.0))   # runs until preempted: the server steps at 100 Hz throughout
            time.sleep(5.0)   # warm-up
            figures = {'no_page': _window(seconds, dashboard, server, commands, feedback, bench)}
            with HeadlessChromium() as browser:
                page = browser.context.new_page()
                page.goto(url)
                page.wait_for_selector('#conn.connected', timeout=60000)
                time.sleep(3.0)
                count = "() => [Dash.received, Number(document.getElementById('points').textContent)]"
                messages0, points0 = page.evaluate(count)
                figures['one_page'] = _window(seconds, dashboard, server, commands, feedback, bench)
                messages1, points1 = page.evaluate(count)
                wall = figures['one_page']['seconds']
                figures['one_page']['page_messages_per_s'] = round((messages1 - messages0) / wall, 1)
                figures['one_page']['page_points_per_s'] = round((points1 - points0) / wall, 1)
            time.sleep(3.0)
            figures['no_page_again'] = _window(seconds, dashboard, server, commands, feedback, bench)
        finally:
            commands.close()
            feedback.close()
            cmd_pos.unregister()
    figures['dashboard_cpu_one_page_minus_no_page'] = round(
        figures['one_page']['dashboard_cpu_percent_of_a_core'] - figures['no_page']['dashboard_cpu_percent_of_a_core'], 2)
    return figures


# (name, function) pairs for bench.BENCHES
BENCHES = [('dashboard_cost', dashboard_cost)]
