// The bench report page (OUT_DIR/report.html of `voxprm bench`): Chart.js charts of the runs that
// voxprm embeds as JSON in <script id="voxprm-bench" type="application/json"> (its fields:
// src/voxprm/scene/bench_report.h). Per problem: time to solve (box plots on a log axis, unsolved
// runs marked at the time limit), the share of runs solved, and the length of the solved paths,
// one box or bar per configuration, OMPL's rows beside voxprm's, coloured by family.
//
// window.voxprmReport exposes { ready, charts: [{ id, problem, kind, type, datasets }], error,
// instances() (the Chart.js objects) } for tests and scripts.
import { Chart, registerables } from 'chart.js';
import { BoxPlotController, BoxAndWiskers } from '@sgratzl/chartjs-chart-boxplot';

Chart.register(...registerables, BoxPlotController, BoxAndWiskers);

// A colour per family: OMPL's own planners and samplers, OMPL's PRM with voxprm's voxel sampler,
// voxprm's planner (colour-blind-safe Okabe-Ito hues).
const FAMILIES = {
  ompl: { name: "OMPL (OMPL's own sampling)", fill: 'rgba(0, 114, 178, 0.35)', line: '#0072b2' },
  'ompl-voxel': {
    name: "OMPL's PRM with voxprm's voxel sampler",
    fill: 'rgba(204, 121, 167, 0.35)',
    line: '#a0527d',
  },
  voxprm: { name: "voxprm's planners", fill: 'rgba(230, 159, 0, 0.35)', line: '#b77d00' },
};
const UNSOLVED = '#d55e00';

Chart.defaults.font.size = 13;
Chart.defaults.color = '#222';
Chart.defaults.animation = false;

// Seconds with 3 significant digits, trailing zeros dropped: "2 s", "1.25 s", "87.3 ms".
function fmtSeconds(s) {
  if (s === null || s === undefined) return '-';
  const short = (v) => String(Number(v.toPrecision(3)));
  if (s >= 100) return s.toFixed(0) + ' s';
  if (s >= 1) return short(s) + ' s';
  return short(s * 1000) + ' ms';
}

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

// One dataset of a box or bar per configuration, each coloured by its family; the legend names
// the families (legend()). One dataset rather than one per family: Chart.js would leave a slot
// for every family's (empty) element on each configuration, or draw nulls as degenerate boxes.
// A configuration without a value (no solved path to measure) is drawn transparent.
function configDataset(rows, type, values, extra = {}) {
  const data = rows.map(values);
  const colour = (key) => rows.map((r, i) => (data[i] === null ? 'rgba(0,0,0,0)' : FAMILIES[r.config.family][key]));
  return {
    type,
    label: 'configurations',
    data,
    backgroundColor: colour('fill'),
    borderColor: colour('line'),
    borderWidth: 1.5,
    ...extra,
  };
}

// The legend: a swatch per family present, then the chart's other datasets (the time limit,
// the unsolved runs) with their own marks.
function legend(rows) {
  const present = Object.entries(FAMILIES).filter(([f]) => rows.some((r) => r.config.family === f));
  return {
    position: 'top',
    labels: {
      usePointStyle: true,
      generateLabels(chart) {
        const items = present.map(([, style]) => ({
          text: style.name,
          fillStyle: style.fill,
          strokeStyle: style.line,
          lineWidth: 1.5,
          pointStyle: 'rect',
          hidden: false,
          datasetIndex: 0,
        }));
        chart.data.datasets.forEach((d, i) => {
          if (i === 0) return;
          items.push({
            text: d.label,
            fillStyle: d.backgroundColor || d.borderColor,
            strokeStyle: d.borderColor,
            lineWidth: d.pointBorderWidth || d.borderWidth,
            lineDash: d.borderDash,
            pointStyle: d.showLine === false ? d.pointStyle : 'line',
            hidden: !chart.isDatasetVisible(i),
            datasetIndex: i,
          });
        });
        return items;
      },
    },
    // A family's entry stands for part of dataset 0: clicking it hides nothing.
    onClick(e, item, leg) {
      if (item.datasetIndex === 0) return;
      const chart = leg.chart;
      chart.setDatasetVisibility(item.datasetIndex, !chart.isDatasetVisible(item.datasetIndex));
      chart.update();
    },
  };
}

function axisTitle(text) {
  return { display: true, text, font: { size: 13, weight: 'bold' } };
}

function xAxis() {
  return {
    title: axisTitle('configuration (planner, sampler, threads)'),
    ticks: { autoSkip: false, maxRotation: 60, minRotation: 30 },
  };
}

// A box of the data's five numbers (bench_report.h), whiskers at the extremes and every run a
// dot; null without one (no solved run).
function boxOf(b) {
  if (!b) return null;
  return {
    min: b.min,
    q1: b.q1,
    median: b.median,
    q3: b.q3,
    max: b.max,
    whiskerMin: b.min,
    whiskerMax: b.max,
    items: b.values,
    outliers: [],
  };
}

const BOX_STYLE = { itemRadius: 2.5, itemStyle: 'circle', itemBackgroundColor: 'rgba(0,0,0,0.45)', outlierRadius: 0 };

// A chart of one value per configuration of `rows`: the families' legend, a title and subtitle,
// the tooltip's `label` callback, the configurations' x axis and the chart's own `y` axis.
function configChart(canvas, rows, { type, datasets, title, subtitle, label, y }) {
  return new Chart(canvas, {
    ...(type ? { type } : {}),
    data: { labels: rows.map((r) => r.config.label), datasets },
    options: {
      responsive: true,
      maintainAspectRatio: false,
      plugins: {
        title: { display: true, text: title, font: { size: 15 } },
        subtitle: { display: true, text: subtitle },
        legend: legend(rows),
        tooltip: { callbacks: { label } },
      },
      scales: { x: xAxis(), y },
    },
  });
}

function timeChart(canvas, problem, rows) {
  const datasets = [configDataset(rows, 'boxplot', (r) => boxOf(r.time_s), BOX_STYLE)];
  datasets.push({
    type: 'line',
    label: `time limit (${fmtSeconds(problem.time_limit_s)})`,
    data: rows.map(() => problem.time_limit_s),
    borderColor: '#555',
    borderDash: [6, 4],
    borderWidth: 1.5,
    pointRadius: 0,
    fill: false,
  });
  const unsolved = rows.filter((r) => r.solved < r.runs);
  datasets.push({
    type: 'line',
    label: 'unsolved runs (marked at the time limit)',
    data: unsolved.map((r) => ({ x: r.config.label, y: problem.time_limit_s, row: r })),
    showLine: false,
    pointStyle: 'crossRot',
    pointRadius: 9,
    pointHoverRadius: 11,
    pointBorderWidth: 3,
    borderColor: UNSOLVED,
    backgroundColor: UNSOLVED,
  });
  return configChart(canvas, rows, {
    datasets,
    title: `${problem.name}: time to solve`,
    subtitle: 'box: quartiles and median; whiskers: min and max over all runs; dots: runs',
    label(ctx) {
      const raw = ctx.raw;
      if (raw && raw.row) {
        const r = raw.row;
        return `${r.runs - r.solved} of ${r.runs} runs unsolved at ${fmtSeconds(problem.time_limit_s)}`;
      }
      if (ctx.dataset.type === 'line') return `time limit ${fmtSeconds(problem.time_limit_s)}`;
      const r = rows[ctx.dataIndex];
      return [
        `${r.config.label}: ${r.runs} runs, ${r.solved} solved`,
        `median ${fmtSeconds(r.time_s.median)} (quartiles ${fmtSeconds(r.time_s.q1)} to ${fmtSeconds(r.time_s.q3)})`,
        `min ${fmtSeconds(r.time_s.min)}, max ${fmtSeconds(r.time_s.max)}`,
      ];
    },
    y: {
      type: 'logarithmic',
      // Room above the time limit for its marks.
      max: 1.8 * Math.max(problem.time_limit_s, ...rows.map((r) => r.time_s.max)),
      title: axisTitle('time to solve (s, log scale)'),
      // Chart.js puts a tick at every 1..9 x 10^k: label 1, 2 and 5 of each decade when
      // there are many, all of them when the data span less than about a decade.
      ticks: {
        callback(v, i, ticks) {
          const lead = Math.round(v / 10 ** Math.floor(Math.log10(v) + 1e-9));
          return ticks.length <= 10 || [1, 2, 5].includes(lead) ? fmtSeconds(v) : '';
        },
      },
    },
  });
}

function successChart(canvas, problem, rows) {
  return configChart(canvas, rows, {
    type: 'bar',
    datasets: [configDataset(rows, 'bar', (r) => (r.runs > 0 ? (100 * r.solved) / r.runs : 0))],
    title: `${problem.name}: runs solved`,
    subtitle: `within the time limit of ${fmtSeconds(problem.time_limit_s)}`,
    label(ctx) {
      const r = rows[ctx.dataIndex];
      return `${r.solved} of ${r.runs} runs solved (${ctx.parsed.y.toFixed(0)} %)`;
    },
    y: { min: 0, max: 100, title: axisTitle('runs solved (%)'), ticks: { callback: (v) => v + ' %' } },
  });
}

function lengthChart(canvas, problem, rows) {
  return configChart(canvas, rows, {
    datasets: [configDataset(rows, 'boxplot', (r) => boxOf(r.path_length), BOX_STYLE)],
    title: `${problem.name}: path length of the solved runs`,
    subtitle: "the path each side returns (OMPL's after its simplification); none drawn where no run solved",
    label(ctx) {
      const r = rows[ctx.dataIndex];
      const l = r.path_length;
      if (!l) return `${r.config.label}: no run solved`;
      return [
        `${r.config.label}: ${r.solved} solved paths`,
        `median ${l.median.toPrecision(4)} (quartiles ${l.q1.toPrecision(4)} to ${l.q3.toPrecision(4)})`,
      ];
    },
    y: { beginAtZero: false, grace: '10%', title: axisTitle("path length (OMPL's SE(3) distance)") },
  });
}

function table(rows) {
  const t = el('table');
  const head = el('tr');
  for (const h of ['configuration', 'runs', 'solved', 'median time', 'time quartiles', 'median path length'])
    head.appendChild(el('th', {}, h));
  t.appendChild(head);
  for (const r of rows) {
    const tr = el('tr');
    const swatch = el('span', { class: 'swatch', style: `background:${FAMILIES[r.config.family].line}` });
    const name = el('td');
    name.appendChild(swatch);
    name.appendChild(document.createTextNode(r.config.label));
    tr.appendChild(name);
    tr.appendChild(el('td', {}, String(r.runs)));
    tr.appendChild(el('td', {}, String(r.solved)));
    tr.appendChild(el('td', {}, fmtSeconds(r.time_s.median)));
    tr.appendChild(el('td', {}, `${fmtSeconds(r.time_s.q1)} to ${fmtSeconds(r.time_s.q3)}`));
    tr.appendChild(el('td', {}, r.path_length ? r.path_length.median.toPrecision(4) : '-'));
    t.appendChild(tr);
  }
  return t;
}

const STYLE = `
body { font-family: system-ui, sans-serif; margin: 24px; color: #222; max-width: 1400px; }
h1 { font-size: 22px; margin: 0 0 4px; }
h2 { font-size: 18px; margin: 32px 0 8px; border-bottom: 1px solid #ccc; padding-bottom: 4px; }
p.meta { color: #555; margin: 0 0 8px; }
.charts { display: grid; grid-template-columns: repeat(auto-fit, minmax(560px, 1fr)); gap: 16px; }
.chart { position: relative; height: 440px; }
table { border-collapse: collapse; margin-top: 12px; font-size: 13px; }
th, td { border: 1px solid #ddd; padding: 3px 8px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.swatch { display: inline-block; width: 10px; height: 10px; margin-right: 6px; }
`;

const report = { ready: false, charts: [], error: null, instances: () => Object.values(Chart.instances) };
window.voxprmReport = report;

function main() {
  const data = JSON.parse(document.getElementById('voxprm-bench').textContent);
  document.head.appendChild(el('style', {}, STYLE));
  document.body.appendChild(el('h1', {}, data.title));
  document.body.appendChild(
    el(
      'p',
      { class: 'meta' },
      `voxprm ${data.version}: ${data.runs.length} runs of ${data.configs.length} configurations on ` +
        `${data.problems.length} problem${data.problems.length === 1 ? '' : 's'}; every time from the start ` +
        "of each side's set-up to the first path it returns. Data: runs.csv and summary.md beside this page.",
    ),
  );
  data.problems.forEach((problem, p) => {
    const rows = data.summary
      .filter((s) => s.problem === problem.name)
      .map((s) => ({ ...s, config: data.configs[s.config] }));
    const section = el('section', { 'data-problem': problem.name });
    section.appendChild(el('h2', {}, `${problem.name} (time limit ${fmtSeconds(problem.time_limit_s)})`));
    const grid = el('div', { class: 'charts' });
    section.appendChild(grid);
    document.body.appendChild(section);
    for (const [kind, draw] of [
      ['time', timeChart],
      ['solved', successChart],
      ['length', lengthChart],
    ]) {
      const box = el('div', { class: 'chart' });
      const canvas = el('canvas', { id: `chart-${p}-${kind}`, role: 'img', 'aria-label': `${problem.name}: ${kind}` });
      box.appendChild(canvas);
      grid.appendChild(box);
      const chart = draw(canvas, problem, rows);
      report.charts.push({
        id: canvas.id,
        problem: problem.name,
        kind,
        type: chart.config.type,
        datasets: chart.data.datasets.length,
      });
    }
    section.appendChild(table(rows));
  });
  report.ready = true;
}

try {
  main();
} catch (e) {
  report.error = String(e && e.stack ? e.stack : e);
  console.error(report.error);
}
