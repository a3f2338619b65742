// The envelope page's plots (envelope.html, written by apps/simcar/envelope_page.cpp), drawn
// with the shared plotting of plot.js (SimcarPlot, on Chart.js). Layout only: every number is
// the library's (window.SIMCAR_ENVELOPE, the envelope.json as written).
(function () {
  'use strict';
  const D = window.SIMCAR_ENVELOPE;
  const P = window.SimcarPlot;
  P.run(() => {
    const box = document.getElementById('plots');
    D.variables.forEach((name) => {
      const cells = D.cells.filter((c) => c.variable === name).sort((a, b) => a.curve_deg - b.curve_deg);
      if (!cells.length) return;
      const x0 = cells[0].curve_deg, x1 = cells[cells.length - 1].curve_deg;
      const series = [
        {name: 'car: limit', scatter: true, line: true, color: '#000',
          points: cells.filter((c) => c.limit !== null && !c.limit_at_range_end).map((c) => [c.curve_deg, c.limit])},
        {name: 'car: no trip to range end', scatter: true, line: false, marker: 'open', color: '#000',
          points: cells.filter((c) => c.limit_at_range_end).map((c) => [c.curve_deg, c.limit])},
        {name: 'car: trips at range start', scatter: true, line: false, color: '#b00',
          points: cells.filter((c) => c.safe === null && c.trips !== null).map((c) => [c.curve_deg, c.trips])}];
      for (let k = 0; k < 5; k++) {
        const pts = cells.filter((c) => c.classes[k].allowance !== null).map((c) => [c.curve_deg, c.classes[k].allowance]);
        // a class allowance the same at every curvature is a horizontal line over the curvatures' range
        const flat = pts.length > 0 && pts.every((p) => p[1] === pts[0][1]);
        series.push({name: `class ${k + 1} allows`, dash: true, color: P.colors[k],
          points: flat ? [[x0, pts[0][1]], [x1, pts[0][1]]] : pts});
      }
      P.plot(box, {title: `${name}: the car's limit and the classes' allowances`, x: 'curvature, deg', y: name + ', in',
        readout: 'nearest', series: series.filter((s) => s.points.length)});
    });
  });
})();
