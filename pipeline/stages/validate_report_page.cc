// The validation report's page: static HTML, its style, and the script that
// turns the embedded JSON data into tables and plotly.js figures. It loads
// plotly.min.js from its own folder and references nothing else, so it works
// offline from a file:// URL. Angles are shown in degrees (the data are SI).
// When done, #report-status carries data-done, data-plots (figures drawn),
// data-empty (figures without data) and data-errors (script errors), which
// the report test reads; "#all" in the URL draws every maneuver's figure.
#include "stages/validate_report_internal.h"

namespace aeroid {
namespace {

constexpr const char* kStyle = R"CSS(
body { font-family: "Liberation Sans", Arial, sans-serif; margin: 1.5em 2em; color: #222; max-width: 1500px; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; } h2 { font-size: 1.2em; margin-top: 1.8em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.0em; margin: 1em 0 0.3em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.4em 0 1em; }
th, td { border: 1px solid #ddd; padding: 2px 6px; text-align: right; white-space: nowrap; }
th { background: #f3f3f3; } td.l, th.l { text-align: left; }
td.why { white-space: normal; min-width: 30em; max-width: 60em; }
.good { background: #e3f4e3; } .bad { background: #fbe0e0; } .warn { background: #fff3cd; }
.verdict { padding: 0.6em 1em; border-radius: 4px; margin: 0.6em 0; font-weight: bold; }
.note { color: #555; font-size: 0.9em; } pre { background: #f7f7f7; padding: 0.6em; font-size: 0.8em; overflow-x: auto; }
details { margin: 0.3em 0; } summary { cursor: pointer; }
.plots { display: flex; flex-wrap: wrap; gap: 8px; } .plot { border: 1px solid #eee; }
#errors { color: #a00; }
)CSS";

constexpr const char* kScript = R"JS(
'use strict';
const errors = [];
window.addEventListener('error', e => { errors.push(String(e.message)); });
const D = JSON.parse(document.getElementById('report-data').textContent);
const pending = [];
let plots = 0, emptyPlots = 0;
const el = (tag, attrs, ...kids) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  for (const k of kids) e.append(k instanceof Node ? k : document.createTextNode(String(k)));
  return e;
};
const main = document.getElementById('main');
const add = (...kids) => { for (const k of kids) main.append(k); };
const fmt = (v, d = 4) => (v === null || v === undefined || !isFinite(v)) ? '-' : Number(v).toPrecision(d);
const pct = v => (v === null || !isFinite(v)) ? '-' : (100 * v).toFixed(0) + '%';
const DEG = 180 / Math.PI;
function display(unit) {
  if (unit === 'rad') return { f: DEG, unit: 'deg' };
  if (unit === 'rad/s') return { f: DEG, unit: 'deg/s' };
  return { f: 1, unit: unit };
}
const scale = (a, f) => a.map(v => (v === null ? null : v * f));
const improvement = (id, ap) => (id === null || ap === null || !(ap > 0)) ? null : 1 - id / ap;
const cls = v => v === null ? '' : (v > 0 ? 'good' : 'bad');
const COLORS = ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b'];
const MEASURED = '#000000';
const CONFIG = { displaylogo: false, responsive: true };

function plot(div, traces, layout) {
  const points = traces.reduce((n, t) => n + (t.y ? t.y.filter(v => v !== null).length : 0), 0);
  div.dataset.points = points;
  if (points === 0) emptyPlots++;
  plots++;
  layout.margin = layout.margin || { l: 60, r: 20, t: 40, b: 45 };
  layout.font = { family: 'Liberation Sans, Arial', size: 11 };
  if (layout.title) Object.assign(layout.title, { x: 0.01, xanchor: 'left' });  // clear of the mode bar
  pending.push(Plotly.newPlot(div, traces, layout, CONFIG));
}
function table(head, rows, leftCols = 1) {
  const t = el('table');
  t.append(el('tr', {}, ...head.map((h, i) => el('th', i < leftCols ? { class: 'l' } : {}, h))));
  for (const r of rows) {
    const tr = el('tr');
    r.forEach((c, i) => {
      const cell = (c && typeof c === 'object' && !(c instanceof Node)) ? c : { v: c };
      const a = {};
      if (i < leftCols) a.class = 'l';
      if (cell.cls) a.class = (a.class ? a.class + ' ' : '') + cell.cls;
      if (cell.title) a.title = cell.title;
      tr.append(el('td', a, cell.v instanceof Node ? cell.v : String(cell.v)));
    });
    t.append(tr);
  }
  return t;
}

// ---- header and verdict -----------------------------------------------------
const MODEL_AP = 0, MODEL_ID = 1;
add(el('h1', {}, 'Output-error validation: ' + D.aircraft));
add(el('div', { class: 'note' }, 'Model ' + D.model + '; ' + D.maneuvers.length + ' maneuvers (' +
  D.held_out + ' held out, ' + D.training + ' used in the estimation); models: ' + D.models.join(', ') +
  '. Simulated with tau = infinity (no filter update). aeroid ' + D.aeroid_version + '.'));
let verdictText, verdictCls;
if (D.held_out === 0) {
  verdictText = 'No held-out maneuver: every maneuver was used by the estimation (training fit only).';
  verdictCls = 'warn';
} else if (D.channels_not_better.length === 0 && D.worse.length === 0) {
  verdictText = 'The identified model beats the a priori model on every channel of every held-out maneuver.';
  verdictCls = 'good';
  const left = D.departures.filter(x => x.held_out).length;
  if (left) {
    verdictText += ' But its simulation left the flown trajectory on ' + left + ' of them (listed below).';
    verdictCls = 'warn';
  }
} else {
  verdictText = 'The identified model is not better everywhere on the held-out maneuvers: ' +
    (D.channels_not_better.length ? 'in total on ' + D.channels_not_better.join(', ') + '; ' : '') +
    D.worse.length + ' maneuver-channels not better (listed below).';
  verdictCls = 'bad';
}
add(el('div', { class: 'verdict ' + verdictCls, id: 'verdict' }, verdictText));
add(el('details', {}, el('summary', {}, 'Stage summary (text)'), el('pre', {}, D.summary)));
const errorBox = el('div', { id: 'errors' });
add(errorBox);

// ---- totals -----------------------------------------------------------------
add(el('h2', {}, 'Fit totals, held-out and training maneuvers apart'));
add(el('div', { class: 'note' }, 'rms of (simulated - measured) pooled over the maneuvers; a model\'s rms leaves out the maneuvers its simulation diverged in. Improvement = 1 - rms(identified) / rms(a priori), both over the maneuvers neither diverged in. Theil 0 = perfect, 1 = no agreement.'));
function totalsTable(group) {
  const head = ['channel', 'W_j'].concat(D.models.map(m => 'rms ' + m), ['improvement', 'Theil id', 'R\u00b2 id']);
  const rows = D.channels.map((c, j) => {
    const d = display(c.unit);
    const rms = group.models.map(m => m.rms[j]);
    const imp = group.improvement[MODEL_ID][j];
    return [c.name + ' [' + d.unit + ']', fmt(c.weight * d.f, 3)].concat(
      rms.map(v => fmt(v === null ? null : v * d.f)),
      [{ v: pct(imp), cls: cls(imp) }, fmt(group.models[MODEL_ID].theil[j], 3), fmt(group.models[MODEL_ID].r2[j], 3)]);
  });
  return table(head, rows, 1);
}
for (const held of [true, false]) {
  const g = D.groups.find(x => x.kind === 'all' && x.held_out === held);
  if (!g) continue;
  add(el('h3', {}, (held ? 'Held-out' : 'Training') + ' maneuvers (' + g.maneuvers + '; improvement over the ' + g.common[MODEL_ID] + ' both simulated)' +
    g.diverged.map((n, j) => n > 0 ? '; ' + D.models[j] + ' diverged in ' + n : '').join('')));
  add(totalsTable(g));
}
if (D.worse.length) {
  add(el('h3', {}, 'Held-out maneuvers and channels where the identified model is not better, and why'));
  add(table(['maneuver', 'channel', 'rms identified', 'rms a priori', 'why (as far as known)'],
    D.worse.map(w => {
      const ch = D.channels.find(x => x.name === w.channel), d = display(ch ? ch.unit : '');
      const u = ch ? ' ' + d.unit : '';
      return [w.maneuver, w.channel, w.rms_identified === null ? '-' : fmt(w.rms_identified * d.f) + u,
              w.rms_apriori === null ? '-' : fmt(w.rms_apriori * d.f) + u, { v: w.why, cls: 'l why' }];
    }), 2));
}

if (D.departures.length) {
  add(el('h3', {}, 'Maneuvers whose identified simulation left the flown trajectory'));
  add(el('div', { class: 'note' }, 'Alpha or beta more than 5 deg from the measurement, or the airspeed more than 10 %, at some sample. Their errors stay in the totals above, where they dominate rms and R\u00b2. Where the a priori simulation leaves too, the airframe grows any model error: in output error nothing draws a simulation back to the measurements (the estimate stage\'s filter-error fit is the closer test).'));
  add(table(['maneuver', 'group', 'channel', 'left at', 'largest error', 'why (as far as known)'],
    D.departures.map(x => {
      const ch = D.channels.find(c => c.name === x.channel), d = display(ch ? ch.unit : '');
      return [x.maneuver, x.held_out ? 'held out' : 'training', x.channel, fmt(x.time) + ' s',
              fmt(x.largest_error * d.f) + (ch ? ' ' + d.unit : ''), { v: x.why, cls: 'l why' }];
    }), 2));
}

// ---- per maneuver type and flight condition -----------------------------------
add(el('h2', {}, 'Totals per maneuver type and flight condition'));
add(el('div', { class: 'note' }, 'Cells: improvement of the identified model over the a priori one (hover for the rms values).'));
{
  const head = ['group', 'set', 'maneuvers'].concat(D.channels.map(c => c.name));
  const rows = D.groups.filter(g => g.kind !== 'all').map(g => [g.kind + ': ' + g.name, g.held_out ? 'held out' : 'training', g.maneuvers].concat(
    D.channels.map((c, j) => {
      const d = display(c.unit);
      const id = g.models[MODEL_ID].rms[j], ap = g.models[MODEL_AP].rms[j];
      const imp = g.improvement[MODEL_ID][j];
      return { v: pct(imp), cls: cls(imp), title: 'identified ' + fmt(id === null ? null : id * d.f) + ', a priori ' + fmt(ap === null ? null : ap * d.f) + ' ' + d.unit };
    })));
  add(table(head, rows, 2));
}

// ---- per maneuver -----------------------------------------------------------
add(el('h2', {}, 'Maneuvers, worst first'));
add(el('div', { class: 'note' }, 'Ordered by the identified model\'s weighted cost per residual (diverged first). Cells: improvement over the a priori model per channel.'));
add(table(['maneuver', 'set', 'type', 'condition', 'cost id', 'cost a priori'].concat(D.channels.map(c => c.name)),
  D.maneuvers.map(m => [m.id, m.held_out ? 'held out' : 'training', m.type, m.condition,
    m.runs[MODEL_ID].diverged ? { v: 'diverged', cls: 'bad' } : fmt(m.runs[MODEL_ID].cost),
    m.runs[MODEL_AP].diverged ? 'diverged' : fmt(m.runs[MODEL_AP].cost)].concat(
    D.channels.map((c, j) => {
      const imp = (m.runs[MODEL_ID].diverged || m.runs[MODEL_AP].diverged) ? null :
        improvement(m.runs[MODEL_ID].metrics.rms[j], m.runs[MODEL_AP].metrics.rms[j]);
      return { v: pct(imp), cls: cls(imp), title: 'Theil ' + fmt(m.runs[MODEL_ID].metrics.theil[j], 3) + ', R\u00b2 ' + fmt(m.runs[MODEL_ID].metrics.r2[j], 3) + ', whiteness p ' + fmt(m.runs[MODEL_ID].metrics.p[j], 2) };
    }))), 4));

add(el('h2', {}, 'Time histories: measured, identified and a priori (output error)'));
const drawAll = location.hash === '#all';
function drawManeuver(m, div) {
  const nc = D.channels.length, cols = 2, rows = Math.ceil(nc / cols);
  const traces = [], layout = { height: 150 * rows + 60, width: 1300, showlegend: true,
    legend: { orientation: 'h', y: 1.0, yanchor: 'bottom' }, title: { text: m.id + ' (' + m.type + ', ' + m.condition + ', ' + (m.held_out ? 'held out' : 'training') + ')' },
    grid: { rows: rows, columns: cols, pattern: 'independent', roworder: 'top to bottom' } };
  D.channels.forEach((c, j) => {
    const d = display(c.unit), ax = j === 0 ? '' : String(j + 1);
    traces.push({ x: m.t, y: scale(m.measured[j], d.f), name: 'measured', legendgroup: 'measured', showlegend: j === 0, xaxis: 'x' + ax, yaxis: 'y' + ax, line: { color: MEASURED, width: 1 } });
    m.runs.forEach((r, k) => {
      if (r.diverged) return;
      traces.push({ x: m.t, y: scale(r.sim[j], d.f), name: D.models[k], legendgroup: D.models[k], showlegend: j === 0, xaxis: 'x' + ax, yaxis: 'y' + ax,
        line: { color: COLORS[k % COLORS.length], width: 1.2, dash: k === MODEL_AP ? 'dot' : 'solid' } });
    });
    layout['yaxis' + ax] = { title: { text: c.name + ' [' + d.unit + ']', font: { size: 10 } } };
    layout['xaxis' + ax] = { title: j >= nc - cols ? { text: 't [s]' } : undefined };
  });
  plot(div, traces, layout);
}
D.maneuvers.forEach((m, i) => {
  const div = el('div', { class: 'plot timehistory', id: 'th-' + i });
  const diverged = m.runs.map((r, k) => r.diverged ? D.models[k] + ' diverged' : '').filter(Boolean).join(', ');
  const det = el('details', {}, el('summary', {}, m.id + ' - ' + m.type + ', ' + m.condition + ', ' + (m.held_out ? 'held out' : 'training') + (diverged ? ' (' + diverged + ')' : '')), div);
  add(det);
  let drawn = false;
  const draw = () => { if (!drawn) { drawn = true; drawManeuver(m, div); } };
  det.addEventListener('toggle', () => { if (det.open) draw(); });
  if (i < 3 || drawAll) { det.open = true; draw(); }
});

// ---- coefficients (Fig. 3) ---------------------------------------------------
add(el('h2', {}, 'Coefficients against alpha, lines of Mach: total, a priori and increment'));
add(el('div', { class: 'note' }, 'At zero sideslip, rates and controls; dC/dx plots: the derivative by a variable x that multiplies increment terms (per SI unit of x). Band: total \u00b1 2 sigma of the increment (Cramer-Rao, scaled by the fit). Shaded: the alpha range the maneuvers flew at that Mach; outside it the increment is an extrapolation.'));
if (!D.coefficients.length) add(el('div', { class: 'note' }, 'No coefficient curves: the maneuvers have no known Mach and altitude, or the model has no increment terms.'));
{
  const box = el('div', { class: 'plots' });
  add(box);
  for (const c of D.coefficients) {
    const div = el('div', { class: 'plot coefficient' });
    box.append(div);
    const x = c.alpha.map(a => a * DEG), traces = [], shapes = [];
    c.lines.forEach((l, k) => {
      const color = COLORS[k % COLORS.length], name = 'M ' + l.mach.toFixed(2);
      const upper = l.total.map((v, i) => v + 2 * l.sigma[i]), lower = l.total.map((v, i) => v - 2 * l.sigma[i]);
      traces.push({ x: x.concat(x.slice().reverse()), y: upper.concat(lower.slice().reverse()), fill: 'toself', fillcolor: color + '33', line: { width: 0 }, hoverinfo: 'skip', name: name + ' \u00b12\u03c3', legendgroup: name, showlegend: false });
      traces.push({ x: x, y: l.total, name: name + ' total', legendgroup: name, line: { color: color, width: 2 } });
      traces.push({ x: x, y: l.apriori, name: name + ' a priori', legendgroup: name, line: { color: color, width: 1, dash: 'dash' } });
      traces.push({ x: x, y: l.increment, name: name + ' increment', legendgroup: name, line: { color: color, width: 1, dash: 'dot' } });
      if (l.flown[0] !== null) shapes.push({ type: 'rect', xref: 'x', yref: 'paper', x0: l.flown[0] * DEG, x1: l.flown[1] * DEG, y0: 0, y1: 1, fillcolor: color, opacity: 0.08, line: { width: 0 } });
    });
    plot(div, traces, { title: { text: c.coefficient }, width: 640, height: 420, shapes: shapes, xaxis: { title: { text: 'alpha [deg]' } }, yaxis: { title: { text: c.coefficient } } });
  }
}

// ---- structure ----------------------------------------------------------------
add(el('h2', {}, 'Model structure: residual against number of parameters'));
if (!D.structure) add(el('div', { class: 'note' }, 'No structure artifact given (aeroid-validate --structure).'));
else {
  add(el('div', { class: 'note' }, D.structure.source + ': best subset of every size per equation; the chosen size is marked.'));
  const box = el('div', { class: 'plots' });
  add(box);
  for (const e of D.structure.equations) {
    const div = el('div', { class: 'plot structure' });
    box.append(div);
    const i = e.num_parameters.indexOf(e.chosen_parameters);
    const traces = [{ x: e.num_parameters, y: e.rss, mode: 'lines+markers', name: 'RSS', marker: { size: 4, color: e.proven.map(p => p ? '#1f77b4' : '#ff7f0e') } }];
    if (i >= 0) traces.push({ x: [e.chosen_parameters], y: [e.rss[i]], mode: 'markers', name: 'chosen (' + e.criterion + ')', marker: { size: 12, symbol: 'star', color: '#d62728' } });
    plot(div, traces, { title: { text: e.name + ': ' + (i >= 0 ? e.chosen_parameters + ' parameters' : 'none chosen') }, width: 440, height: 320, showlegend: false,
      xaxis: { title: { text: 'parameters' } }, yaxis: { title: { text: 'residual (RSS)' }, type: 'log' } });
    div.title = e.reason;
  }
  add(el('div', { class: 'note' }, 'Blue: proven optimal; orange: best found within the time budget. Selected: ' + D.structure.selected.join(', ')));
}

// ---- tau schedule -------------------------------------------------------------
add(el('h2', {}, 'The tau schedule: cost and parameters across the cases'));
{
  const s = D.estimates.schedule;
  const labels = s.map((c, i) => 'case ' + (i + 1) + ': tau ' + fmt(c.tau, 3) + ' s');
  const box = el('div', { class: 'plots' });
  add(box);
  const cost = el('div', { class: 'plot schedule' });
  box.append(cost);
  plot(cost, [{ x: labels, y: s.map(c => c.initial_cost), name: 'start of case', mode: 'lines+markers' },
              { x: labels, y: s.map(c => c.final_cost), name: 'end of case', mode: 'lines+markers' }],
       { title: { text: 'cost L' }, width: 560, height: 360, yaxis: { type: 'log', title: { text: 'cost' } } });
  const values = el('div', { class: 'plot schedule' });
  box.append(values);
  plot(values, D.estimates.names.map((n, j) => ({ x: labels, y: s.map(c => c.values[j]), name: n, mode: 'lines+markers' })),
       { title: { text: 'estimates after each case' }, width: 760, height: 360, showlegend: D.estimates.names.length <= 20 });
  add(table(['case', 'tau [s]', 'iterations', 'cost at start', 'cost at end', 'termination'],
    s.map((c, i) => [i + 1, fmt(c.tau, 3), c.iterations, fmt(c.initial_cost, 6), fmt(c.final_cost, 6), c.termination]), 1));
}

// ---- estimates ----------------------------------------------------------------
add(el('h2', {}, 'Estimates'));
add(el('div', { class: 'note' }, 'Bound: Cramer-Rao standard error scaled by the fit. Flagged: bound larger than the value; tau-sensitive: moved by more than its bound between the schedule\'s last two tau cases (the bound does not cover the filter\'s time constant). K_e = ' + fmt(D.estimates.engine_scale) + (D.estimates.engine_scale_estimated ? ' (estimated)' : ' (held)') + '.'));
add(table(['parameter', 'value', 'bound', 'bound / |value|', 'flags'],
  D.estimates.parameters.map(p => [p.name, fmt(p.value, 6), fmt(p.bound, 3), p.value ? pct(Math.abs(p.bound / p.value)) : '-',
    { v: [p.flagged ? 'bound > value' : '', p.tau_sensitive ? 'tau-sensitive' : '', p.not_excited ? 'not excited (held)' : '', p.unidentifiable ? 'unidentifiable' : ''].filter(Boolean).join(', '), cls: (p.flagged || p.tau_sensitive || p.unidentifiable) ? 'bad l' : 'l' }]), 1));
add(el('h3', {}, 'Correlations over 0.9'));
add(D.estimates.correlations.length ? table(['parameter', 'parameter', 'r'], D.estimates.correlations.map(c => [c.a, c.b, fmt(c.r, 3)]), 2)
  : el('div', { class: 'note' }, 'None.'));

// ---- calibration --------------------------------------------------------------
add(el('h2', {}, 'Calibration (kinematic stage)'));
if (!D.calibration) add(el('div', { class: 'note' }, 'No calibration artifact given.'));
else {
  const c = D.calibration;
  add(table(['parameter', 'value', 'bound', 'unit', 'estimated', 'identifiable'],
    c.names.map((n, j) => { const d = display(c.units[j]); return [n, fmt(c.values[j] * d.f, 4), c.free[j] ? fmt(c.bounds[j] * d.f, 3) : '-', d.unit, c.free[j] ? 'yes' : 'no', c.identifiable[j] ? 'yes' : { v: 'no', cls: 'bad' }]; }), 1));
  add(table(['channel', 'noise rms'], c.noise_channels.map((n, j) => {
    const ch = D.channels.find(x => x.name === n), d = display(ch ? ch.unit : (['airspeed'].includes(n) ? 'm/s' : n === 'altitude' ? 'm' : 'rad'));
    return [n, fmt(c.noise[j] * d.f, 3) + ' ' + d.unit];
  }), 1));
}

// ---- status for tests ---------------------------------------------------------
Promise.all(pending).catch(e => errors.push(String(e))).finally(() => {
  const status = document.getElementById('report-status');
  status.dataset.plots = plots;
  status.dataset.empty = emptyPlots;
  status.dataset.errors = errors.length;
  status.dataset.done = '1';
  if (errors.length) errorBox.textContent = 'Script errors: ' + errors.join('; ');
});
)JS";

}  // namespace

std::string ReportPageHtml(const std::string& title, const std::string& data_json) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  for (char c : title)
    html += c == '<' ? std::string("&lt;") : c == '&' ? "&amp;" : std::string(1, c);
  html += "</title>\n<style>";
  html += kStyle;
  html += "</style>\n<script src=\"plotly.min.js\"></script>\n</head>\n<body>\n";
  html += "<div id=\"main\"></div>\n<div id=\"report-status\" data-done=\"0\"></div>\n";
  html += "<script type=\"application/json\" id=\"report-data\">";
  html += data_json;
  html += "</script>\n<script>";
  html += kScript;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace aeroid
