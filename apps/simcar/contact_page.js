// The contact page's plots (contact.html, written by apps/simcar/contact_page.cpp), drawn with
// the shared plotting of plot.js (SimcarPlot, on Chart.js). Layout only: every number is the
// library's (window.SIMCAR_CONTACT, the table's rows).
(function () {
  'use strict';
  const D = window.SIMCAR_CONTACT;
  const P = window.SimcarPlot;
  P.run(() => {
    const box = document.getElementById('plots');
    const R = D.rows;
    const pts = (key) => R.y.map((y, i) => [y, R[key][i]]);
    const yf = D.flange_contact_y;
    const note = yf === null ? 'the flange does not touch within the table\'s reach'
                             : `the flange first touches at y = ±${Number(yf).toPrecision(4)} in`;
    const plot = (title, y, series) => P.plot(box, {title, x: 'lateral shift y, in', y, readout: 'x', note, series});
    plot('Rolling-radius difference, left less right', 'delta r, in', [{name: 'delta r', points: pts('delta_r')}]);
    plot('Contact angles', 'contact angle, deg',
      [{name: 'left wheel', points: pts('angle_left')}, {name: 'right wheel', points: pts('angle_right')}]);
    plot('Wheelset roll (+ left side up)', 'roll, mrad', [{name: 'roll', points: pts('roll')}]);
    plot('Where each wheel touches: its profile coordinate from the tape line (+ field side)', 'on the wheel, in',
      [{name: 'left wheel', points: pts('wheel_y_left')}, {name: 'right wheel', points: pts('wheel_y_right')}]);
  });
})();
