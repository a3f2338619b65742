// The plotting shared by simcar's HTML pages (report.html, envelope.html), embedded in each page
// after Chart.js 3 (Debian's libjs-chart.js) by the build (apps/simcar/embed_scripts.cmake).
// SimcarPlot.plot(container, spec) draws one full-width chart with a title and a legend above
// the data, rounded ticks, a grid, drag-to-zoom (double-click or "reset zoom" to undo), a
// read-out of the values under the cursor, the rail joints as vertical lines, and CSV export of
// its series; SimcarPlot.finish() writes the checks the headless tests read from <body>.
(function () {
  'use strict';
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message)));
  const colors = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#17becf', '#7f7f7f'];
  let entries = [];  // {card, chart, spec, empty, group, points}
  let drag = null;   // {entry, start}: a zoom being dragged

  function el(name, cls, parent) {
    const e = document.createElement(name);
    if (cls) e.className = cls;
    if (parent) parent.appendChild(e);
    return e;
  }
  // numbers for ticks (float noise removed) and for the read-out (5 significant digits)
  const tick = (v) => String(+Number(v).toPrecision(10));
  const num = (v) => (Number.isFinite(v) ? String(+Number(v).toPrecision(5)) : String(v));

  // the read-out of a trace: for each shown series, its point nearest the cursor in x (a
  // series sorted in x is searched by bisection, any other one point by point)
  Chart.Interaction.modes.simcarX = function (chart, e) {
    const pos = Chart.helpers.getRelativePosition(e, chart);
    const items = [];
    chart.data.datasets.forEach((ds, di) => {
      const els = chart.getDatasetMeta(di).data;
      if (!chart.isDatasetVisible(di) || !els.length) return;
      let k = 0;
      if (ds.simcarSorted) {
        let lo = 0, hi = els.length - 1;
        while (hi - lo > 1) {
          const m = (lo + hi) >> 1;
          if (els[m].x < pos.x) lo = m; else hi = m;
        }
        k = Math.abs(els[lo].x - pos.x) <= Math.abs(els[hi].x - pos.x) ? lo : hi;
      } else {
        els.forEach((p, i) => { if (Math.abs(p.x - pos.x) < Math.abs(els[k].x - pos.x)) k = i; });
      }
      items.push({element: els[k], datasetIndex: di, index: k});
    });
    return items;
  };

  // the rail joints (ft along the track) as vertical lines behind the data: left rail solid,
  // right rail dashed
  function jointsPlugin(joints) {
    return {
      id: 'simcarJoints',
      beforeDatasetsDraw(chart) {
        if (!joints) return;
        const ctx = chart.ctx, a = chart.chartArea, x = chart.scales.x;
        ctx.save();
        ctx.beginPath();
        ctx.rect(a.left, a.top, a.right - a.left, a.bottom - a.top);
        ctx.clip();
        ctx.strokeStyle = '#9a9a9a';
        ctx.lineWidth = 1;
        [['left', []], ['right', [5, 4]]].forEach(([side, dash]) => {
          ctx.setLineDash(dash);
          (joints[side] || []).forEach((p) => {
            if (p < x.min || p > x.max) return;
            const px = Math.round(x.getPixelForValue(p)) + 0.5;
            ctx.beginPath();
            ctx.moveTo(px, a.top);
            ctx.lineTo(px, a.bottom);
            ctx.stroke();
          });
        });
        ctx.restore();
      },
    };
  }
  // marks the canvas once Chart.js has drawn it (read by the headless tests)
  const drawnPlugin = {
    id: 'simcarDrawn',
    afterDraw(chart) { chart.canvas.setAttribute('data-simcar-drawn', String(chart.$simcarPoints)); },
  };

  // zoom: an x range rounded to a tenth of its order of magnitude, or null for the whole data;
  // the charts of one group (a run's time histories) zoom together
  function roundedRange(a, b) {
    const step = Math.pow(10, Math.floor(Math.log10(b - a)) - 1);
    return {min: +(Math.floor(a / step) * step).toPrecision(12), max: +(Math.ceil(b / step) * step).toPrecision(12)};
  }
  function zoom(entry, range) {
    entries.filter((t) => t.chart && (t === entry || (entry.group && t.group === entry.group))).forEach((t) => {
      const o = t.chart.options.scales.x;
      o.min = range ? range.min : undefined;
      o.max = range ? range.max : undefined;
      t.chart.update('none');
    });
  }
  const canvasX = (entry, e) => e.clientX - entry.chart.canvas.getBoundingClientRect().left;
  function startDrag(entry, e) {
    const a = entry.chart.chartArea, r = entry.chart.canvas.getBoundingClientRect();
    const x = e.clientX - r.left, y = e.clientY - r.top;
    if (e.button !== 0 || x < a.left || x > a.right || y < a.top || y > a.bottom) return;
    drag = {entry, start: x};
    e.preventDefault();
  }
  function moveDrag(e) {
    if (!drag) return;
    const a = drag.entry.chart.chartArea, x = Math.min(Math.max(canvasX(drag.entry, e), a.left), a.right);
    const s = drag.entry.band.style;
    s.display = 'block';
    s.left = Math.min(x, drag.start) + 'px';
    s.width = Math.abs(x - drag.start) + 'px';
    s.top = a.top + 'px';
    s.height = a.bottom - a.top + 'px';
  }
  function endDrag(e) {
    if (!drag) return;
    const d = drag, a = d.entry.chart.chartArea;
    drag = null;
    d.entry.band.style.display = 'none';
    const x = Math.min(Math.max(canvasX(d.entry, e), a.left), a.right);
    if (Math.abs(x - d.start) < 4) return;
    const sc = d.entry.chart.scales.x;
    zoom(d.entry, roundedRange(sc.getValueForPixel(Math.min(x, d.start)), sc.getValueForPixel(Math.max(x, d.start))));
  }
  window.addEventListener('mousemove', moveDrag);
  window.addEventListener('mouseup', endDrag);

  // CSV of one series (index) or of every series ('all'): a row per point
  function csv(entry, which) {
    const ds = entry.chart.data.datasets;
    const q = (s) => (/[",\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s);
    const rows = [['series', entry.spec.x, entry.spec.y].map(q).join(',')];
    (which === 'all' ? ds : [ds[which]])
      .forEach((d) => d.data.forEach((p) => rows.push(q(d.label) + ',' + p.x + ',' + p.y)));
    return rows.join('\n') + '\n';
  }
  const csvPrefix = 'data:text/csv;charset=utf-8,';
  const csvUrl = (text) => csvPrefix + encodeURIComponent(text);
  function download(name, text) {
    const a = el('a', null, document.body);
    a.href = csvUrl(text);
    a.download = name;
    a.click();
    a.remove();
  }
  const slug = (s) => s.toLowerCase().replace(/[^a-z0-9.]+/g, '-').replace(/^-|-$/g, '').slice(0, 80) || 'plot';

  // plot(container, {title, x, y, series: [{name, points: [[x, y]], scatter, line, dash, color,
  //   marker: 'open'}], lines: [series drawn dashed], joints: {left: [ft], right: [ft]},
  //   readout: 'x' (every series at the cursor's x) or 'nearest' (the nearest point), group, note})
  function plot(container, spec) {
    const card = el('div', 'plot', container);
    el('div', 'plot-title', card).textContent = spec.title;
    const entry = {card, chart: null, spec, group: spec.group || null, empty: false};
    entries.push(entry);
    const all = spec.series.concat((spec.lines || []).map((l) => Object.assign({dash: true}, l)));
    let points = 0;
    const datasets = all.map((s, i) => {
      const c = s.color || colors[i % colors.length];
      const data = [];
      for (const p of s.points) if (Number.isFinite(p[0]) && Number.isFinite(p[1])) data.push({x: p[0], y: p[1]});
      points += data.length;
      let sorted = true;
      for (let k = 1; k < data.length && sorted; k++) sorted = data[k].x >= data[k - 1].x;
      return {label: s.name, data, showLine: s.line !== undefined ? s.line : !s.scatter, borderColor: c,
        backgroundColor: s.marker === 'open' ? '#fff' : c, pointBorderColor: c, borderWidth: s.dash ? 1.3 : 1.6,
        borderDash: s.dash ? [6, 3] : [], pointRadius: s.scatter ? 3.5 : 0, pointHoverRadius: s.scatter ? 5 : 3,
        pointStyle: s.marker === 'open' ? 'rect' : 'circle', hitRadius: 4, simcarSorted: sorted};
    });
    if (!points) {
      entry.empty = true;
      el('div', 'plot-empty', card).textContent = 'no data';
      return null;
    }
    const bar = el('div', 'plot-bar', card);
    const reset = el('button', null, bar);
    reset.textContent = 'reset zoom';
    const pick = el('select', null, bar);
    [['all', 'all series']].concat(datasets.map((d, i) => [String(i), d.label])).forEach(([v, t]) => {
      const o = el('option', null, pick);
      o.value = v;
      o.textContent = t;
    });
    const save = el('button', null, bar);
    save.textContent = 'CSV';
    el('span', 'plot-hint', bar).textContent = 'drag across the plot to zoom, double-click to reset' +
      (spec.joints ? '; grey lines: rail joints (solid left rail, dashed right rail)' : '') +
      (spec.note ? '; ' + spec.note : '');
    const wrap = el('div', 'plot-canvas', card);
    const canvas = el('canvas', null, wrap);
    entry.band = el('div', 'zoom-band', wrap);
    const trace = spec.readout === 'x';
    // room around scattered points (a trace's distance axis ends at its data)
    const axis = (text, grace) => ({type: 'linear', title: {display: true, text}, grid: {color: '#e6e6e6'},
      ticks: {callback: tick, maxRotation: 0, includeBounds: false}, grace});  // a zoom's ends get no tick of their own
    const chart = new Chart(canvas, {
      type: 'scatter',
      data: {datasets},
      options: {
        animation: false, responsive: true, maintainAspectRatio: false, parsing: false,
        interaction: trace ? {mode: 'simcarX', intersect: false} : {mode: 'nearest', intersect: false},
        scales: {x: axis(spec.x, trace ? 0 : '8%'), y: axis(spec.y, '8%')},
        plugins: {
          legend: {position: 'top', labels: {boxWidth: 26, boxHeight: 3, font: {size: 11}}},
          tooltip: {callbacks: {
            title: (items) => (trace && items.length ? `${spec.x}: ${num(items[0].parsed.x)}` : ''),
            label: (it) => trace ? `${it.dataset.label}: ${num(it.parsed.y)}`
                                 : `${it.dataset.label}: ${num(it.parsed.x)}, ${num(it.parsed.y)}`,
          }},
        },
      },
      plugins: [jointsPlugin(spec.joints), drawnPlugin],
    });
    chart.$simcarPoints = points;
    chart.draw();  // once more, now that the points' count is known
    entry.chart = chart;
    canvas.addEventListener('mousedown', (e) => startDrag(entry, e));
    canvas.addEventListener('dblclick', () => zoom(entry, null));
    reset.addEventListener('click', () => zoom(entry, null));
    save.addEventListener('click', () => download(slug(spec.title) + '.csv', csv(entry, pick.value)));
    return chart;
  }

  // removes the charts drawn in `container` (a page redrawing one run's plots)
  function clear(container) {
    entries.filter((t) => container.contains(t.card)).forEach((t) => t.chart && t.chart.destroy());
    entries = entries.filter((t) => !container.contains(t.card));
    container.innerHTML = '';
  }

  // the checks the headless tests read: charts drawn, none empty, no script error; the CSV of
  // the first chart holds each of its points (and its data: URL decodes to it); a drag across the first chart zooms it (and its
  // group) and a double-click resets it; where each canvas lies (for the screenshot's check)
  function selfCheck() {
    const e = entries.find((t) => t.chart);
    if (!e) return 'no chart';
    const n = e.chart.data.datasets.reduce((k, d) => k + d.data.length, 0);
    const text = csv(e, 'all');
    if (text.split('\n').length !== n + 2 || decodeURIComponent(csvUrl(text).slice(csvPrefix.length)) !== text) return 'csv';
    const r = e.chart.canvas.getBoundingClientRect(), a = e.chart.chartArea;
    const at = (f) => ({clientX: r.left + a.left + f * (a.right - a.left), clientY: r.top + (a.top + a.bottom) / 2,
      button: 0, bubbles: true});
    const before = [e.chart.scales.x.min, e.chart.scales.x.max];
    e.chart.canvas.dispatchEvent(new MouseEvent('mousedown', at(0.3)));
    window.dispatchEvent(new MouseEvent('mousemove', at(0.5)));
    window.dispatchEvent(new MouseEvent('mouseup', at(0.6)));
    const zoomed = [e.chart.scales.x.min, e.chart.scales.x.max];
    const w = before[1] - before[0];
    if (!(zoomed[0] > before[0] + 0.2 * w && zoomed[1] < before[1] - 0.3 * w && zoomed[1] > zoomed[0])) return 'zoom';
    const peers = entries.filter((t) => t.chart && e.group && t.group === e.group);
    if (peers.some((t) => t.chart.scales.x.min !== zoomed[0] || t.chart.scales.x.max !== zoomed[1])) return 'group zoom';
    e.chart.canvas.dispatchEvent(new MouseEvent('dblclick', {bubbles: true}));
    if (e.chart.scales.x.min !== before[0] || e.chart.scales.x.max !== before[1]) return 'reset';
    return 'ok';
  }
  function finish() {
    const body = document.body;
    const drawn = entries.filter((t) => t.chart && t.chart.canvas.hasAttribute('data-simcar-drawn')).length;
    const empty = entries.filter((t) => t.empty).length;
    // the self-check moves the first chart: only on request (the tests open page.html#check)
    const check = /(^#|&)check(&|$)/.test(location.hash) ? selfCheck() : 'not run';
    body.setAttribute('data-plots', String(entries.length));
    body.setAttribute('data-drawn-plots', String(drawn));
    body.setAttribute('data-empty-plots', String(empty));
    body.setAttribute('data-self-check', check);
    body.setAttribute('data-canvas-rects', entries.filter((t) => t.chart).map((t) => {
      const r = t.chart.canvas.getBoundingClientRect();
      return [r.left + window.scrollX, r.top + window.scrollY, r.width, r.height].map(Math.round).join(',');
    }).join(';'));
    body.setAttribute('data-errors', String(errors.length));
    const ok = errors.length === 0 && empty === 0 && entries.length > 0 && drawn === entries.length &&
      (check === 'ok' || check === 'not run');
    body.setAttribute('data-status', ok ? 'ok' : 'bad');
  }
  // run(main): the page's main, then the checks; an exception is reported in <body> and rethrown
  function run(main) {
    try {
      main();
      finish();
    } catch (e) {
      document.body.setAttribute('data-status', 'error: ' + e.message);
      throw e;
    }
  }

  // the page's address after '#': name=value pairs joined by '&' (report.html#overlay=a,b)
  function hashParam(name) {
    const m = location.hash.slice(1).split('&').map((p) => p.split('=')).find((p) => p[0] === name);
    return m ? decodeURIComponent(m[1] || '') : null;
  }

  window.SimcarPlot = {plot, clear, run, hashParam, colors};
})();
