// batch.html: table, plots and failures over the batch rows. Text only via textContent.
(function () {
  'use strict';
  var rows = JSON.parse(document.getElementById('batch-data').textContent);
  var page = (window.__batch = { ready: false, rows: rows });
  var el = archimedesElement;
  var ok = rows.filter(function (r) { return !r.error; });
  var failed = rows.length - ok.length;
  var seconds = rows.reduce(function (s, r) { return s + r.seconds; }, 0);
  document.getElementById('totals').textContent = rows.length + ' assemblies, ' + ok.length + ' planned, ' + failed +
      ' failed, ' + ok.filter(function (r) { return r.feasible; }).length + ' feasible; ' + seconds.toFixed(1) + ' s of planning';

  // ---- table ---------------------------------------------------------------------------
  var columns = [
    ['id', 'id'], ['parts', 'parts'], ['inferred_fits', 'inferred fits'], ['feasible', 'feasible'],
    ['score', 'score'], ['best_cost', 'best cost'], ['log10_count_linear', 'log10 linear'],
    ['log10_count_trees', 'log10 trees'], ['level', 'moves to first removal'],
    ['seconds', 'seconds'], ['error', 'error']
  ];
  var sortKey = 'id', ascending = true;
  var table = document.getElementById('table');
  function value(r, key) { var v = r[key]; return v === null || v === undefined ? -Infinity : v; }
  function draw() {
    table.textContent = '';
    var head = el('tr');
    columns.forEach(function (c) {
      var th = el('th', c[1] + (c[0] === sortKey ? (ascending ? ' \u25b2' : ' \u25bc') : ''));
      th.addEventListener('click', function () {
        ascending = sortKey === c[0] ? !ascending : true;
        sortKey = c[0];
        draw();
      });
      head.appendChild(th);
    });
    head.appendChild(el('th', 'report'));
    table.appendChild(head);
    rows.slice().sort(function (a, b) {
      var x = value(a, sortKey), y = value(b, sortKey);
      var c = typeof x === 'string' ? String(x).localeCompare(String(y)) : x - y;
      return ascending ? c : -c;
    }).forEach(function (r) {
      var tr = el('tr', null, r.error ? 'failed' : '');
      tr.appendChild(el('td', r.id));
      tr.appendChild(el('td', r.error ? '' : r.parts, 'num'));
      tr.appendChild(el('td', r.error ? '' : r.inferred_fits, 'num'));
      tr.appendChild(el('td', r.error ? '' : r.feasible ? 'yes' : 'no'));
      tr.appendChild(el('td', r.error ? '' : r.score.toFixed(1), 'num'));
      tr.appendChild(el('td', r.best_cost === null ? '' : r.best_cost, 'num'));
      tr.appendChild(el('td', r.log10_count_linear === null ? '' : r.log10_count_linear.toFixed(2) + (r.counts_exact ? '' : ' \u2265'), 'num'));
      tr.appendChild(el('td', r.log10_count_trees === null ? '' : r.log10_count_trees.toFixed(2), 'num'));
      tr.appendChild(el('td', r.level === null || r.level === undefined ? '' : r.level, 'num'));
      tr.appendChild(el('td', r.seconds.toFixed(2), 'num'));
      tr.appendChild(el('td', r.error));
      tr.appendChild(archimedesReportCell(r.report));
      table.appendChild(tr);
    });
    page.sortKey = sortKey;
    page.ascending = ascending;
  }
  draw();

  // ---- plots (SVG) ---------------------------------------------------------------------
  var ns = 'http://www.w3.org/2000/svg';
  function svgEl(tag, attrs, text) {
    var e = document.createElementNS(ns, tag);
    Object.keys(attrs).forEach(function (k) { e.setAttribute(k, attrs[k]); });
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function frame(id, xLabel, yLabel) {
    var svg = svgEl('svg', { viewBox: '0 0 320 240' });
    svg.appendChild(svgEl('line', { x1: 40, y1: 200, x2: 310, y2: 200, stroke: '#555' }));
    svg.appendChild(svgEl('line', { x1: 40, y1: 10, x2: 40, y2: 200, stroke: '#555' }));
    svg.appendChild(svgEl('text', { x: 175, y: 232, 'font-size': 11, 'text-anchor': 'middle' }, xLabel));
    svg.appendChild(svgEl('text', { x: 12, y: 105, 'font-size': 11, 'text-anchor': 'middle', transform: 'rotate(-90 12 105)' }, yLabel));
    document.getElementById(id).appendChild(svg);
    return svg;
  }
  function ticks(svg, min, max, horizontal) {
    [min, (min + max) / 2, max].forEach(function (v, i) {
      var t = (+v.toPrecision(3)).toString();
      if (horizontal) svg.appendChild(svgEl('text', { x: 40 + i * 135, y: 214, 'font-size': 10, 'text-anchor': 'middle' }, t));
      else svg.appendChild(svgEl('text', { x: 36, y: 203 - i * 95, 'font-size': 10, 'text-anchor': 'end' }, t));
    });
  }
  function scatter(id, points, xLabel, yLabel) {
    var svg = frame(id, xLabel, yLabel);
    if (!points.length) return;
    var xs = points.map(function (p) { return p[0]; }), ys = points.map(function (p) { return p[1]; });
    var x0 = Math.min.apply(null, xs), x1 = Math.max.apply(null, xs), y0 = Math.min(0, Math.min.apply(null, ys)), y1 = Math.max.apply(null, ys);
    if (x1 === x0) x1 = x0 + 1;
    if (y1 === y0) y1 = y0 + 1;
    ticks(svg, x0, x1, true);
    ticks(svg, y0, y1, false);
    points.forEach(function (p) {
      var c = svgEl('circle', { cx: 40 + (p[0] - x0) / (x1 - x0) * 270, cy: 200 - (p[1] - y0) / (y1 - y0) * 190, r: 3, fill: '#1f77b4', 'fill-opacity': 0.7 });
      c.appendChild(svgEl('title', {}, p[2]));
      svg.appendChild(c);
    });
  }
  (function histogram() {
    var svg = frame('plot-score', 'assemblability score', 'assemblies');
    var bins = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
    ok.forEach(function (r) { bins[Math.min(9, Math.floor(r.score / 10))]++; });
    var top = Math.max(1, Math.max.apply(null, bins));
    ticks(svg, 0, 100, true);
    ticks(svg, 0, top, false);
    bins.forEach(function (n, i) {
      var h = n / top * 190;
      svg.appendChild(svgEl('rect', { x: 40 + i * 27 + 1, y: 200 - h, width: 25, height: h, fill: '#2ca02c' }));
    });
  })();
  scatter('plot-time', ok.map(function (r) { return [r.parts, r.seconds, r.id]; }), 'parts', 'seconds');
  scatter('plot-counts', ok.filter(function (r) { return r.log10_count_linear !== null; })
      .map(function (r) { return [r.parts, r.log10_count_linear, r.id]; }), 'parts', 'log10 count_linear');

  var failures = document.getElementById('failures');
  rows.filter(function (r) { return r.error; }).forEach(function (r) { failures.appendChild(el('li', r.id + ': ' + r.error)); });
  if (!failed) failures.appendChild(el('li', 'none'));
  page.ready = true;
})();
