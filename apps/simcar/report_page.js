// The report page's plots (embedded in report.html by io/report.cpp). Plain SVG, no library.
(function () {
  'use strict';
  const D = window.SIMCAR_DATA;
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message)));
  const NS = 'http://www.w3.org/2000/svg';
  const colors = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#17becf', '#7f7f7f'];

  function el(name, attrs, parent) {
    const e = document.createElementNS(NS, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }

  // plot(container, {title, x, y, series: [{name, points: [[x, y]], scatter, dash}], lines})
  function plot(container, spec) {
    const W = 460, H = 280, L = 62, R = 12, T = 28, B = 44;
    const svg = el('svg', {width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: 'plot'});
    container.appendChild(svg);
    let pts = [];
    spec.series.forEach((s) => (pts = pts.concat(s.points)));
    (spec.lines || []).forEach((s) => (pts = pts.concat(s.points)));
    pts = pts.filter((p) => isFinite(p[0]) && isFinite(p[1]));
    el('text', {x: W / 2, y: 16, 'text-anchor': 'middle', class: 'title'}, svg).textContent = spec.title;
    if (!pts.length) {
      el('text', {x: W / 2, y: H / 2, 'text-anchor': 'middle'}, svg).textContent = 'no data';
      return svg;
    }
    let x0 = Math.min(...pts.map((p) => p[0])), x1 = Math.max(...pts.map((p) => p[0]));
    let y0 = Math.min(...pts.map((p) => p[1])), y1 = Math.max(...pts.map((p) => p[1]));
    if (x1 === x0) { x0 -= 1; x1 += 1; }
    if (y1 === y0) { y0 -= 1; y1 += 1; }
    const pad = 0.05 * (y1 - y0); y0 -= pad; y1 += pad;
    const sx = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
    const sy = (y) => H - B - ((y - y0) / (y1 - y0)) * (H - T - B);
    el('rect', {x: L, y: T, width: W - L - R, height: H - T - B, class: 'frame'}, svg);
    for (let i = 0; i <= 4; i++) {
      const xv = x0 + ((x1 - x0) * i) / 4, yv = y0 + ((y1 - y0) * i) / 4;
      el('text', {x: sx(xv), y: H - B + 14, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = +xv.toPrecision(3);
      el('text', {x: L - 4, y: sy(yv) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = +yv.toPrecision(3);
    }
    el('text', {x: (L + W - R) / 2, y: H - 8, 'text-anchor': 'middle', class: 'label'}, svg).textContent = spec.x;
    el('text', {x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle', class: 'label',
      transform: `rotate(-90 12 ${(T + H - B) / 2})`}, svg).textContent = spec.y;
    const all = spec.series.concat((spec.lines || []).map((l) => Object.assign({dash: true}, l)));
    all.forEach((s, i) => {
      const c = s.color || colors[i % colors.length];
      const ps = s.points.filter((p) => isFinite(p[0]) && isFinite(p[1]));
      if (s.scatter) {
        ps.forEach((p) => el('circle', {cx: sx(p[0]), cy: sy(p[1]), r: 3, fill: c, class: 'datum'}, svg));
      } else if (ps.length) {
        el('path', {d: ps.map((p, k) => (k ? 'L' : 'M') + sx(p[0]).toFixed(1) + ' ' + sy(p[1]).toFixed(1)).join(''),
          stroke: c, fill: 'none', 'stroke-width': 1.4, 'stroke-dasharray': s.dash ? '5 3' : '', class: 'datum'}, svg);
      }
      el('text', {x: L + 6, y: T + 14 + 13 * i, fill: c, class: 'legend'}, svg).textContent = s.name;
    });
    return svg;
  }

  function series(run, channel) {
    const t = run.trace;
    if (!t) return [];
    const xi = t.columns.indexOf('distance_ft'), yi = t.columns.indexOf(channel);
    return t.rows.map((r) => [r[xi], r[yi]]);
  }

  function drawHistories(id) {
    const box = document.getElementById('histories');
    box.innerHTML = '';
    const run = D.runs.find((r) => r.id === id);
    if (!run) return;
    document.getElementById('history-title').textContent = run.description || run.id;
    const f = (ch) => series(run, ch);
    plot(box, {title: 'Fig. 5.2-1: axle 1 position relative to the track', x: 'distance, ft', y: 'in',
      series: [{name: 'axle 1 lateral', points: f('axle1_lateral_in')},
               {name: 'semi-clearance CR_1', points: f('axle1_semi_clearance_in')}]});
    plot(box, {title: 'Fig. 5.2-2: axle 1 lateral forces on the rails', x: 'distance, ft', y: 'lbf',
      series: [{name: 'left (outer) wheel', points: f('axle1_left_lateral_force_lbf')},
               {name: 'right (inner) wheel', points: f('axle1_right_lateral_force_lbf')}]});
    plot(box, {title: 'Fig. 5.2-3: axle 1 L/V (outward +)', x: 'distance, ft', y: 'L/V',
      series: [{name: 'left', points: f('axle1_left_l_over_v')}, {name: 'right', points: f('axle1_right_l_over_v')}]});
    plot(box, {title: 'Fig. 5.2-5: truck A wheel vertical forces', x: 'distance, ft', y: 'lbf',
      series: [{name: 'left', points: f('truck_a_left_wheel_vertical_force_lbf')},
               {name: 'right', points: f('truck_a_right_wheel_vertical_force_lbf')}]});
    plot(box, {title: 'flange overlap beyond contact, axle 1', x: 'distance, ft', y: 'in',
      series: [{name: 'left', points: f('axle1_left_flange_overlap_in')},
               {name: 'right', points: f('axle1_right_flange_overlap_in')}]});
    plot(box, {title: 'Fig. 5.2-10: lateral stiffness to prevent wheel drop', x: 'distance, ft', y: 'lbf/in',
      series: [{name: 'axle 1 left force / drop distance', points: f('axle1_left_force_per_drop_distance_lbf_per_in')}]});
    plot(box, {title: 'body roll', x: 'distance, ft', y: 'deg', series: [{name: 'roll', points: f('body_roll_deg')}]});
    // the wheel drop cross plot with the rail restraint line (Fig. 2.4-6, §5.6)
    const t = run.trace, c = t ? t.columns : [];
    const pts = t ? t.rows.map((r) => [r[c.indexOf('axle1_right_drop_distance_in')],
      (Math.max(0, r[c.indexOf('axle1_left_lateral_force_lbf')]) + Math.max(0, -r[c.indexOf('axle1_right_lateral_force_lbf')])) / 1000]) : [];
    plot(box, {title: 'Figs. 2.4-6, 5.4-4: spreading force against distance to drop', x: 'distance to wheel drop, in',
      y: 'sum of outward rail forces, kips', series: [{name: 'axle 1', points: pts, scatter: true}],
      lines: [{name: 'rail restraint: (d + 1.14)/0.067', points: [[0, 1.14 / 0.067], [2.5, 3.64 / 0.067]]}]});
  }

  function byKey(runs, key) {
    const m = new Map();
    runs.forEach((r) => { const k = r[key]; if (!m.has(k)) m.set(k, []); m.get(k).push(r); });
    return [...m.entries()].sort((a, b) => a[0] - b[0]);
  }

  function drawStudyPlots() {
    const box = document.getElementById('study-plots');
    const ok = D.runs.filter((r) => r.status !== 'failed');
    const cusp = ok.filter((r) => r.kind === 'cusp');
    const mk = (list, xkey, ykey, group, filter) => byKey(list.filter(filter), group).map(([g, rs]) => ({
      name: `${group.replace('_', ' ')} ${g}`, scatter: true, points: rs.map((r) => [r[xkey], r[ykey]])}));
    plot(box, {title: 'Fig. 5.4-1: peak outer force against maximum gauge (mu 0.375, min 56.5)', x: 'maximum gauge, in',
      y: 'lbf', series: mk(cusp, 'gauge_max_in', 'peak_force', 'curve_deg', (r) => r.mu === 0.375 && r.gauge_min_in === 56.5)});
    plot(box, {title: 'Fig. 5.4-2: peak outer force against minimum gauge', x: 'minimum gauge, in', y: 'lbf',
      series: mk(cusp, 'gauge_min_in', 'peak_force', 'curve_deg', () => true)});
    plot(box, {title: 'Fig. 5.4-3: peak outer force against friction', x: 'mu', y: 'lbf',
      series: mk(cusp, 'mu', 'peak_force', 'curve_deg', () => true),
      lines: [{name: 'Nadal, mu 0.5: 28,007 lb', points: [[0.375, 28007], [0.5, 28007]]}]});
    const sine = ok.filter((r) => r.kind === 'sine' && r.curve_deg === 0 && r.speed_mph === 25);
    plot(box, {title: 'Figs. 5.6-2 to 5.6-5: peak force against wavelength, tangent, 25 mph', x: 'wavelength, ft', y: 'lbf',
      series: byKey(sine, 'sine_double_amplitude_in').map(([a, rs]) => ({name: `${a} in p/p`, scatter: true,
        points: rs.map((r) => [r.sine_wavelength_ft, r.peak_force])}))});
    const lim = D.sine_limits;
    plot(box, {title: 'Sec. 6.1.5: critical double amplitude against wavelength (57.75 in, 25 mph)', x: 'wavelength, ft',
      y: 'in p/p', series: lim.map((l) => ({name: `${l.curve_deg} deg simcar`, points: l.points}))
        .concat(D.sine_report.map((l) => ({name: `${l.curve_deg} deg report`, points: l.points, dash: true})))});
    const gl = D.gauge_limits;
    plot(box, {title: 'Sec. 6.1.3: largest maximum gauge without incipient wheel drop', x: 'curvature, deg',
      y: 'maximum gauge, in', series: gl.map((l) => ({name: `min ${l.gauge_min_in} simcar`, points: l.points}))
        .concat([{name: 'report bands', points: D.gauge_report, dash: true}])});
    const rock = ok.filter((r) => r.kind === 'rock');
    plot(box, {title: 'Fig. 2.2-1: peak body roll against speed, tangent, tight gauge', x: 'mph', y: 'deg',
      series: byKey(rock, 'crosslevel_cusp_in').map(([x, rs]) => ({name: `low joints ${x} in`,
        points: rs.sort((a, b) => a.speed_mph - b.speed_mph).map((r) => [r.speed_mph, r.roll])}))});
  }

  // the sweeps: peak roll with the speed rising and falling (Fig. 2.2-1, jump phenomena)
  function drawSweeps(box) {
    (D.sweeps || []).forEach((sw) => {
      const branch = (b) => sw.points.filter((p) => p.branch === b && p.measures.roll_exceeds_5deg)
        .map((p) => [p.value, p.measures.roll_exceeds_5deg.value]);
      plot(box, {title: `Fig. 2.2-1, ${sw.id}: peak body roll, ${sw.vary} rising and falling`, x: sw.vary, y: 'deg',
        series: [{name: 'rising (from the run before)', points: branch('up')},
                 {name: 'falling (from the run before)', points: branch('down'), dash: true}]});
    });
    const a = D.runs.find((r) => r.id === 'x-2'), b = D.runs.find((r) => r.id === 'x-6-14mph');
    if (a && b && a.trace && b.trace)
      plot(box, {title: 'Fig. 5.5-1: body roll, 10 deg curve, 14 mph', x: 'distance, ft', y: 'deg',
        series: [{name: '1/2 in crosslevel cusps (x/2)', points: series(a, 'body_roll_deg')},
                 {name: '5/8 in (Fig. 5.5-1)', points: series(b, 'body_roll_deg')}]});
  }

  function main() {
    const sel = document.getElementById('run-select');
    D.runs.filter((r) => r.trace).forEach((r) => {
      const o = document.createElement('option');
      o.value = r.id; o.textContent = r.id; sel.appendChild(o);
    });
    sel.value = D.runs.some((r) => r.id === 'sample') ? 'sample' : (sel.options[0] || {}).value;
    sel.addEventListener('change', () => drawHistories(sel.value));
    drawHistories(sel.value);
    drawStudyPlots();
    drawSweeps(document.getElementById('study-plots'));
    // for the headless check: every plot must have data
    const plots = [...document.querySelectorAll('svg.plot')];
    const empty = plots.filter((p) => !p.querySelector('.datum')).length;
    document.body.setAttribute('data-plots', String(plots.length));
    document.body.setAttribute('data-empty-plots', String(empty));
    document.body.setAttribute('data-errors', String(errors.length));
    document.body.setAttribute('data-status', errors.length === 0 && empty === 0 && plots.length > 0 ? 'ok' : 'bad');
  }
  try { main(); } catch (e) { document.body.setAttribute('data-status', 'error: ' + e.message); throw e; }
})();
