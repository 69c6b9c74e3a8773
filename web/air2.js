// The AIR-2 page: the unrolled path growing, desired vs obtained x_dot, y_dot, theta_dot, mode and
// phase, a cmd_vel pad; STOP cancels the goal.
'use strict';
const WINDOW_S = 60;
let path = [];
let desired = [0, 0, 0];
let pathDirty = false;
const axes = ['x_dot', 'y_dot', 'theta_dot'];
const series = [[], [], []].map(() => [[], [], []]);   // per axis: t, desired, obtained
const charts = ['vx', 'vy', 'vtheta'].map((id, k) => Dash.chart(document.getElementById(id), axes[k] + (k < 2 ? ' (m/s)' : ' (rad/s)'), [
  { label: 'desired', stroke: '#d33', width: 1.5 },
  { label: 'obtained', stroke: '#07c', width: 1 },
], 170, k < 2 ? 0.02 : 0.05));
let chartsDirty = false;

function drawPath() {
  const canvas = document.getElementById('path');
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  document.getElementById('path-points').textContent = path.length;
  if (!path.length) return;
  let [minX, maxX, minY, maxY] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const [x, y] of path) { minX = Math.min(minX, x); maxX = Math.max(maxX, x); minY = Math.min(minY, y); maxY = Math.max(maxY, y); }
  const span = Math.max(maxX - minX, maxY - minY, 0.2) * 1.15;   // metres shown, equal scales
  const cx = (minX + maxX) / 2, cy = (minY + maxY) / 2;
  const scale = Math.min(canvas.width, canvas.height) / span;
  const px = (x) => canvas.width / 2 + (x - cx) * scale, py = (y) => canvas.height / 2 - (y - cy) * scale;
  ctx.strokeStyle = '#eee'; ctx.fillStyle = '#888'; ctx.font = '12px sans-serif';
  const step = Math.pow(10, Math.floor(Math.log10(span / 2)));
  for (let g = Math.ceil((cx - span) / step) * step; g < cx + span; g += step) {
    ctx.beginPath(); ctx.moveTo(px(g), 0); ctx.lineTo(px(g), canvas.height); ctx.stroke();
    ctx.fillText(g.toFixed(2), px(g) + 2, canvas.height - 4);
  }
  for (let g = Math.ceil((cy - span) / step) * step; g < cy + span; g += step) {
    ctx.beginPath(); ctx.moveTo(0, py(g)); ctx.lineTo(canvas.width, py(g)); ctx.stroke();
    ctx.fillText(g.toFixed(2), 2, py(g) - 2);
  }
  ctx.strokeStyle = '#07c'; ctx.lineWidth = 2; ctx.beginPath();
  path.forEach(([x, y], i) => (i ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
  ctx.stroke();
  ctx.fillStyle = '#000'; ctx.beginPath(); ctx.arc(px(path[0][0]), py(path[0][1]), 4, 0, 2 * Math.PI); ctx.fill();
  const [lx, ly] = path[path.length - 1];
  ctx.fillStyle = '#d33'; ctx.beginPath(); ctx.arc(px(lx), py(ly), 5, 0, 2 * Math.PI); ctx.fill();
}
function addSamples(m) {
  for (let i = 0; i < m.t.length; i++) {
    axes.forEach((axis, k) => {
      series[k][0].push(m.t[i]); series[k][1].push(desired[k]); series[k][2].push(m[axis][i]);
    });
  }
  const last = m.t.length ? m.t[m.t.length - 1] : null;
  if (last !== null) {
    series.forEach((s) => { let drop = 0; while (drop < s[0].length && s[0][drop] < last - WINDOW_S) drop++; if (drop) s.forEach((c) => c.splice(0, drop)); });
  }
  chartsDirty = true;
}
function draw() {
  if (pathDirty) { drawPath(); pathDirty = false; }
  if (chartsDirty) { charts.forEach((c, k) => c.setData(series[k])); chartsDirty = false; }
  requestAnimationFrame(draw);
}
requestAnimationFrame(draw);

Dash.on('hello', (m) => {
  document.getElementById('title').textContent = `AIR-2: action ${m.action}`;
  document.getElementById('limits').textContent = `limits: |(x_dot, y_dot)| <= ${m.max_linear_speed} m/s, |theta_dot| <= ${m.max_angular_speed} rad/s`;
});
Dash.on('history', (m) => { series.forEach((s) => s.forEach((c) => c.splice(0))); addSamples(m); });
Dash.on('samples', addSamples);
Dash.on('reset', (m) => { series.forEach((s) => s.forEach((c) => c.splice(0))); chartsDirty = true; Dash.message(m.why, false); });
Dash.on('path', (m) => { if (m.reset) path = []; path = path.concat(m.points); pathDirty = true; });
Dash.on('feedback', (m) => {
  document.getElementById('mode').textContent = m.mode;
  document.getElementById('phase').textContent = m.phase;
  document.getElementById('xi').textContent = m.xi_R.map((v) => Dash.fmt(v, 4)).join(', ');
});
Dash.on('goals', (m) => {
  Dash.goals(m);
  const active = m.goals.find((g) => ['ACTIVE', 'PENDING', 'PREEMPTING'].includes(g.state));
  desired = active && Array.isArray(active.target) ? active.target : [0, 0, 0];
  if (!active) { document.getElementById('mode').textContent = 'idle (no goal)'; document.getElementById('phase').textContent = '-'; }
});

function sendVel() {
  Dash.send({ op: 'goal', x_dot: document.getElementById('x_dot').value, y_dot: document.getElementById('y_dot').value,
    theta_dot: document.getElementById('theta_dot').value });
}
document.getElementById('send').addEventListener('click', sendVel);
document.getElementById('stop').addEventListener('click', () => Dash.send({ op: 'cancel' }));
const PAD = { forward: [1, 0, 0], back: [-1, 0, 0], left: [0, 1, 0], right: [0, -1, 0], turn_left: [0, 0, 1], turn_right: [0, 0, -1], zero: [0, 0, 0] };
document.querySelectorAll('button[data-pad]').forEach((button) => button.addEventListener('click', () => {
  const [x, y, t] = PAD[button.dataset.pad];
  const speed = document.getElementById('pad_speed').value, turn = document.getElementById('pad_turn').value;
  // the fields show what is sent; the node checks them against the server's limits
  document.getElementById('x_dot').value = x ? (x < 0 ? '-' : '') + speed : '0';
  document.getElementById('y_dot').value = y ? (y < 0 ? '-' : '') + speed : '0';
  document.getElementById('theta_dot').value = t ? (t < 0 ? '-' : '') + turn : '0';
  sendVel();
}));
Dash.connect();
