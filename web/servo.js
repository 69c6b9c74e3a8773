// The servo page: /control/error over a window of ROS time, the goals, the step metrics, the gains.
'use strict';
const data = [[], [], [], []];   // t, setpoint, position, error
let windowS = 20;
let received = 0;
let dirty = false;
const chart = Dash.chart(document.getElementById('plot'), null, [
  { label: 'setpoint', stroke: '#d33', width: 1.5 },
  { label: 'position', stroke: '#07c', width: 1.5 },
  { label: 'error', stroke: '#999', width: 1 },
]);

function trim() {
  const last = data[0].length ? data[0][data[0].length - 1] : 0;
  let drop = 0;
  while (drop < data[0].length && data[0][drop] < last - windowS) drop++;
  if (drop) data.forEach((column) => column.splice(0, drop));
}
function add(message) {
  const n = message.t.length;
  for (let i = 0; i < n; i++) {
    data[0].push(message.t[i]); data[1].push(message.setpoint[i]);
    data[2].push(message.position[i]); data[3].push(message.error[i]);
  }
  received += n;
  if (n) document.getElementById('position').textContent = Dash.fmt(message.position[n - 1], 3);
  document.getElementById('points').textContent = received;
  trim();
  dirty = true;
}
function draw() {
  if (dirty) { chart.setData(data); dirty = false; }
  requestAnimationFrame(draw);
}
requestAnimationFrame(draw);

Dash.on('hello', (m) => {
  document.getElementById('title').textContent = `Servo: ${m.controller === 'pid' ? 'PID' : 'fuzzy'} controller, action ${m.action}`;
  document.getElementById('limits').textContent = `position limits [${Dash.fmt(m.limits[0], 3)}, ${Dash.fmt(m.limits[1], 3)}] rad`;
  document.getElementById('gains').hidden = !m.gains;
  if (m.gains_via) document.getElementById('gains-via').textContent = m.gains_via;
  windowS = m.window;
  const select = document.getElementById('window');
  if (![...select.options].some((o) => Number(o.text) === windowS)) select.add(new Option(String(windowS)));
  select.value = String(windowS);
});
Dash.on('history', (m) => { data.forEach((column) => column.splice(0)); add(m); });
Dash.on('samples', add);
Dash.on('reset', (m) => { data.forEach((column) => column.splice(0)); dirty = true; Dash.message(m.why, false); });
Dash.on('goals', (m) => Dash.goals(m));
Dash.on('gains', (m) => {
  if (!m.reported) return;
  for (const name of ['kp', 'ki', 'kd']) {
    document.getElementById(name + '-reported').textContent = m.reported[name] === undefined ? '-' : String(m.reported[name]);
  }
});
Dash.on('metrics', (m) => {
  const f = m.figures || {};
  document.getElementById('m-rise').textContent = f.rise_time == null ? '-' : Dash.fmt(f.rise_time, 3) + ' s';
  document.getElementById('m-overshoot').textContent = f.overshoot_pct == null ? '-' : Dash.fmt(f.overshoot_pct, 2) + ' %';
  document.getElementById('m-settling').textContent = f.settling_time == null ? '-' : Dash.fmt(f.settling_time, 3) + ' s';
  document.getElementById('m-sse').textContent = f.steady_state_error == null ? '-' : Dash.fmt(f.steady_state_error, 4) + ' rad';
  document.getElementById('m-duration').textContent = f.duration == null ? '-' : Dash.fmt(f.duration, 1) + ' s';
});

document.getElementById('window').addEventListener('change', (e) => { windowS = Number(e.target.value); trim(); dirty = true; });
document.getElementById('send').addEventListener('click', () => Dash.send({ op: 'goal', setpoint: document.getElementById('setpoint').value }));
document.getElementById('setpoint').addEventListener('keydown', (e) => { if (e.key === 'Enter') document.getElementById('send').click(); });
document.getElementById('cancel').addEventListener('click', () => Dash.send({ op: 'cancel' }));
document.querySelectorAll('button[data-gain]').forEach((button) => button.addEventListener('click', () => {
  const name = button.dataset.gain;
  Dash.send({ op: 'gain', name: name, value: document.getElementById(name).value });
}));
Dash.connect();
