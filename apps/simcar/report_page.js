// The report page's plots (report.html, written by apps/simcar/report.cpp), drawn with the
// shared plotting of plot.js (SimcarPlot, on Chart.js). Layout only: every number is in the
// page's data (window.SIMCAR_DATA, and the runs' traces in window.SIMCAR_TRACES).
(function () {
  'use strict';
  const D = window.SIMCAR_DATA;
  const P = window.SimcarPlot;
  const T = window.SIMCAR_TRACES || {};
  D.runs.forEach((r) => (r.trace = T[r.id] || null));
  const find = (id) => D.runs.find((r) => r.id === id);

  function column(run, channel) {
    const t = run.trace;
    return t ? t.values[t.columns.indexOf(channel)] : [];
  }
  function series(run, channel) {
    const x = column(run, 'distance_ft'), y = column(run, channel);
    return x.map((v, k) => [v, y[k]]);
  }

  // the time histories of Figs. 5.2-1 to 5.2-11: [title, y axis, [[series, channel]]]
  const figures = [
    ['Fig. 5.2-1: axle 1 position relative to the track', 'in',
      [['axle 1 lateral', 'axle1_lateral_in'], ['semi-clearance CR_1', 'axle1_semi_clearance_in']]],
    ['Fig. 5.2-2: axle 1 lateral forces on the rails', 'lbf',
      [['left (outer) wheel', 'axle1_left_lateral_force_lbf'], ['right (inner) wheel', 'axle1_right_lateral_force_lbf']]],
    ['Fig. 5.2-3: axle 1 L/V (outward +)', 'L/V', [['left', 'axle1_left_l_over_v'], ['right', 'axle1_right_l_over_v']]],
    ['Fig. 5.2-5: truck A wheel vertical forces', 'lbf',
      [['left', 'truck_a_left_wheel_vertical_force_lbf'], ['right', 'truck_a_right_wheel_vertical_force_lbf']]],
    ['flange overlap beyond contact, axle 1', 'in',
      [['left', 'axle1_left_flange_overlap_in'], ['right', 'axle1_right_flange_overlap_in']]],
    ['Fig. 5.2-10: lateral stiffness to prevent wheel drop', 'lbf/in',
      [['axle 1 left force / drop distance', 'axle1_left_force_per_drop_distance_lbf_per_in']]],
    ['body roll', 'deg', [['roll', 'body_roll_deg']]],
  ];
  const dashes = [false, true];  // the selected run solid, the overlaid ones dashed

  function traceNote(run) {
    const t = run.trace;
    return t.bucket > 1 ? `${run.id}: the smallest and largest value of every ${t.bucket} rows of its ${t.rows} ` +
      'rows (peaks kept)' : `${run.id}: every row of its timeseries.csv`;
  }

  function drawHistories(sel, overlay) {
    const box = document.getElementById('histories');
    P.clear(box);
    const run = find(sel.value);
    if (!run || !run.trace) return;
    const runs = [run].concat([...overlay.selectedOptions].map((o) => find(o.value))
      .filter((r) => r && r !== run && r.trace));
    document.getElementById('history-title').textContent = run.description || run.id;
    const many = runs.length > 1;
    const note = runs.map(traceNote).join('; ');
    figures.forEach(([title, y, chans]) => {
      const s = [];
      runs.forEach((r, ri) => chans.forEach(([name, ch], ci) => s.push({name: many ? `${r.id}: ${name}` : name,
        points: series(r, ch), dash: dashes[Math.min(ri, 1)], color: P.colors[(ri * chans.length + ci) % P.colors.length]})));
      P.plot(box, {title, x: 'distance, ft', y, series: s, joints: run.trace.joints, readout: 'x', group: 'histories',
        note: (many ? `joints of ${run.id}; ` : '') + note});
    });
    // the wheel drop cross plot with the rail restraint line (Fig. 2.4-6, §5.6)
    const cross = (r) => {
      const d = column(r, 'axle1_right_drop_distance_in'), fl = column(r, 'axle1_left_lateral_force_lbf'),
        fr = column(r, 'axle1_right_lateral_force_lbf');
      return d.map((v, k) => [v, (Math.max(0, fl[k]) + Math.max(0, -fr[k])) / 1000]);
    };
    P.plot(box, {title: 'Figs. 2.4-6, 5.4-4: spreading force against distance to drop', x: 'distance to wheel drop, in',
      y: 'sum of outward rail forces, kips', readout: 'nearest',
      series: runs.map((r, ri) => ({name: many ? `${r.id}: axle 1` : 'axle 1', points: cross(r), scatter: true,
        color: P.colors[(2 * ri) % P.colors.length]})),
      lines: [{name: 'rail restraint: (d + 1.14)/0.067', points: [[0, 1.14 / 0.067], [2.5, 3.64 / 0.067]],
        color: '#555'}]});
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
    const plot = (spec) => P.plot(box, Object.assign({readout: 'nearest'}, spec));
    plot({title: 'Fig. 5.4-1: peak outer force against maximum gauge (mu 0.375, min 56.5)', x: 'maximum gauge, in',
      y: 'lbf', series: mk(cusp, 'gauge_max_in', 'peak_force', 'curve_deg', (r) => r.mu === 0.375 && r.gauge_min_in === 56.5)});
    plot({title: 'Fig. 5.4-2: peak outer force against minimum gauge', x: 'minimum gauge, in', y: 'lbf',
      series: mk(cusp, 'gauge_min_in', 'peak_force', 'curve_deg', () => true)});
    plot({title: 'Fig. 5.4-3: peak outer force against friction', x: 'mu', y: 'lbf',
      series: mk(cusp, 'mu', 'peak_force', 'curve_deg', () => true),
      lines: [{name: 'Nadal, mu 0.5: 28,007 lb', points: [[0.375, 28007], [0.5, 28007]]}]});
    const sine = ok.filter((r) => r.kind === 'sine' && r.curve_deg === 0 && r.speed_mph === 25);
    plot({title: 'Figs. 5.6-2 to 5.6-5: peak force against wavelength, tangent, 25 mph', x: 'wavelength, ft', y: 'lbf',
      series: byKey(sine, 'sine_double_amplitude_in').map(([a, rs]) => ({name: `${a} in p/p`, scatter: true,
        points: rs.map((r) => [r.sine_wavelength_ft, r.peak_force])}))});
    plot({title: 'Sec. 6.1.5: critical double amplitude against wavelength (57.75 in, 25 mph)', x: 'wavelength, ft',
      y: 'in p/p', series: D.sine_limits.map((l, i) => ({name: `${l.curve_deg} deg simcar`, points: l.points, scatter: true,
        line: true, color: P.colors[i]}))
        .concat(D.sine_report.map((l, i) => ({name: `${l.curve_deg} deg report`, points: l.points, dash: true,
          color: P.colors[i]})))});
    plot({title: 'Sec. 6.1.3: largest maximum gauge without incipient wheel drop', x: 'curvature, deg',
      y: 'maximum gauge, in', series: D.gauge_limits.map((l) => ({name: `min ${l.gauge_min_in} simcar`, points: l.points,
        scatter: true, line: true}))
        .concat([{name: 'report bands', points: D.gauge_report, dash: true}])});
    const rock = ok.filter((r) => r.kind === 'rock');
    plot({title: 'Fig. 2.2-1: peak body roll against speed, tangent, tight gauge', x: 'mph', y: 'deg',
      series: byKey(rock, 'crosslevel_cusp_in').map(([x, rs]) => ({name: `low joints ${x} in`, scatter: true, line: true,
        points: rs.sort((a, b) => a.speed_mph - b.speed_mph).map((r) => [r.speed_mph, r.roll])}))});
    // the sweeps: peak roll with the speed rising and falling (Fig. 2.2-1, jump phenomena)
    (D.sweeps || []).forEach((sw) => {
      const branch = (b) => sw.points.filter((p) => p.branch === b && p.measures.roll_exceeds_5deg)
        .map((p) => [p.value, p.measures.roll_exceeds_5deg.value]);
      plot({title: `Fig. 2.2-1, ${sw.id}: peak body roll, ${sw.vary} rising and falling`, x: sw.vary, y: 'deg',
        series: [{name: 'rising (from the run before)', points: branch('up'), scatter: true, line: true},
                 {name: 'falling (from the run before)', points: branch('down'), scatter: true, line: true, dash: true}]});
    });
    const a = find('x-2'), b = find('x-6-14mph');
    if (a && b && a.trace && b.trace)
      P.plot(box, {title: 'Fig. 5.5-1: body roll, 10 deg curve, 14 mph', x: 'distance, ft', y: 'deg', readout: 'x',
        joints: a.trace.joints, series: [{name: '1/2 in crosslevel cusps (x/2)', points: series(a, 'body_roll_deg')},
                                         {name: '5/8 in (Fig. 5.5-1)', points: series(b, 'body_roll_deg')}]});
  }

  P.run(() => {
    const sel = document.getElementById('run-select'), overlay = document.getElementById('run-overlay');
    D.runs.filter((r) => r.trace).forEach((r) => {
      [sel, overlay].forEach((s) => {
        const o = document.createElement('option');
        o.value = r.id;
        o.textContent = r.id;
        s.appendChild(o);
      });
    });
    const first = P.hashParam('run');
    sel.value = first && find(first) ? first
      : D.runs.some((r) => r.id === 'sample') ? 'sample' : (sel.options[0] || {}).value;
    const wanted = (P.hashParam('overlay') || '').split(',');
    [...overlay.options].forEach((o) => (o.selected = wanted.includes(o.value)));
    const redraw = () => drawHistories(sel, overlay);
    sel.addEventListener('change', redraw);
    overlay.addEventListener('change', redraw);
    document.getElementById('overlay-clear').addEventListener('click', () => {
      [...overlay.options].forEach((o) => (o.selected = false));
      redraw();
    });
    redraw();
    const overlaid = [...overlay.selectedOptions].filter((o) => o.value !== sel.value).length;
    document.body.setAttribute('data-overlaid', String(overlaid));
    drawStudyPlots();
  });
})();
