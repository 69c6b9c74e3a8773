// The WebSocket shared by both pages: connects, says when it is disconnected, reconnects, and shows
// the server's replies. Everything the page may ask is a small JSON request the node checks first.
'use strict';
const Dash = {
  ws: null,
  handlers: {},
  received: 0,   // messages from the node, for the bench
  on(type, fn) { this.handlers[type] = fn; },
  connect() {
    // a dashboard bound wider than loopback needs its token: the one the page was opened with
    const token = new URLSearchParams(location.search).get('token');
    const ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws' +
      (token ? '?token=' + encodeURIComponent(token) : ''));
    this.ws = ws;
    ws.onopen = () => this.status(true);
    ws.onclose = () => {
      this.status(false);
      setTimeout(() => this.connect(), 1000);
    };
    ws.onmessage = (event) => {
      this.received += 1;
      const message = JSON.parse(event.data);
      if (message.type === 'reply') this.message(message.text, message.ok);
      const handler = this.handlers[message.type];
      if (handler) handler(message);
    };
  },
  status(up) {
    const el = document.getElementById('conn');
    el.textContent = up ? 'connected' : 'disconnected, reconnecting...';
    el.className = up ? 'connected' : 'disconnected';
  },
  send(request) {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) {
      this.message('disconnected from the dashboard: nothing sent', false);
      return;
    }
    this.ws.send(JSON.stringify(request));
  },
  message(text, ok) {
    const el = document.getElementById('message');
    el.textContent = text;
    el.className = ok ? 'ok' : 'error';
  },
  fmt(value, digits) {
    return value === null || value === undefined ? '-' : Number(value).toFixed(digits);
  },
  goals(message) {
    const rows = message.goals.map((g) => {
      const target = Array.isArray(g.target) ? g.target.map((v) => Dash.fmt(v, 3)).join(', ') : Dash.fmt(g.target, 3);
      return `<tr data-state="${g.state}"><td class="target">${target}</td>` +
        `<td class="state state-${g.state}">${g.state}</td><td class="text"></td></tr>`;
    });
    const body = document.getElementById('goals');
    body.innerHTML = rows.join('');
    // the server's texts go in as text, never as HTML
    message.goals.forEach((g, i) => { body.rows[i].cells[2].textContent = g.text; });
    document.getElementById('server').textContent = message.server_up ? 'up' : 'not heard';
  },
  chart(el, title, series, height, minSpan) {
    // minSpan: the y axis shows at least [-minSpan, minSpan], so that noise about 0 is not blown up
    const yRange = minSpan ? (u, min, max) => [Math.min(min, -minSpan), Math.max(max, minSpan)] : undefined;
    const opts = {
      title: title, width: Math.max(280, el.clientWidth - 10), height: height || 260,
      scales: { x: { time: false }, y: yRange ? { range: yRange } : {} },
      series: [{ label: 't (s)' }].concat(series),
      axes: [{ label: 'ROS time (s)' }, {}],
    };
    const chart = new uPlot(opts, series.map(() => []).concat([[]]), el);
    window.addEventListener('resize', () => chart.setSize({ width: Math.max(280, el.clientWidth - 10), height: opts.height }));
    return chart;
  },
};
