// family.html: platform line, variants and their sequences. Text only via textContent.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('family-data').textContent);
  var page = (window.__family = { ready: false, data: data });
  var el = archimedesElement;
  var rows = data.rows;
  document.getElementById('title').textContent = 'Product family: ' + data.name;
  var feasible = rows.filter(function (r) { return !r.error && r.feasible; }).length;
  document.getElementById('totals').textContent = rows.length + ' variants (the base first), ' + feasible + ' assemblable';
  document.getElementById('platform-note').textContent = data.platform.length + ' steps every assemblable variant shares:';
  var platform = document.getElementById('platform');
  data.platform.forEach(function (p) { platform.appendChild(el('li', p)); });

  var variants = document.getElementById('variants');
  var head = el('tr');
  ['variant', 'assemblable', 'best cost', 'change', 'leaves the base at step', 'there it places', 'score', 'report']
      .forEach(function (h) { head.appendChild(el('th', h)); });
  variants.appendChild(head);
  var base = rows[0];
  rows.forEach(function (r) {
    var tr = el('tr');
    tr.appendChild(el('td', r.id));
    tr.appendChild(el('td', r.error ? 'error: ' + r.error : r.feasible ? 'yes' : 'no', r.error || !r.feasible ? 'no' : ''));
    tr.appendChild(el('td', r.best_cost === null ? '' : r.best_cost));
    tr.appendChild(el('td', r.cost_change === null ? '' : (r.cost_change > 0 ? '+' : '') + r.cost_change));
    tr.appendChild(el('td', r.divergence < 0 ? (r === base ? '(base)' : 'never') : r.divergence + 1));
    var there = '';
    if (r.divergence >= 0) {
      there = (r.sequence[r.divergence] || '(ends)') + ' instead of ' + (base.sequence[r.divergence] || '(the end)');
    }
    tr.appendChild(el('td', there));
    tr.appendChild(el('td', r.error ? '' : r.score.toFixed(1)));
    tr.appendChild(archimedesReportCell(r.report));
    variants.appendChild(tr);
  });

  var sequences = document.getElementById('sequences');
  var longest = rows.reduce(function (m, r) { return Math.max(m, r.sequence.length); }, 0);
  var top = el('tr');
  top.appendChild(el('th', 'variant'));
  for (var k = 0; k < longest; k++) top.appendChild(el('th', k + 1));
  sequences.appendChild(top);
  rows.forEach(function (r) {
    var tr = el('tr');
    tr.appendChild(el('th', r.id));
    for (var k = 0; k < longest; k++) {
      var cls = k < data.platform.length ? 'platform' : r.divergence >= 0 && k === r.divergence ? 'diverged'
          : r.divergence >= 0 && k > r.divergence ? 'after' : '';
      tr.appendChild(el('td', r.sequence[k] || '', cls));
    }
    sequences.appendChild(tr);
  });
  page.ready = true;
})();
