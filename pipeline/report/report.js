// report.html's own code: reads the data a4d put in the page (docs/report.md) and builds the 3D
// view (three.js), the timeline and the charts (uPlot), the tables. Poses are camera → world and
// object → world in the map's frame (glTF, y up); cameras are OpenCV cameras (x right, y down,
// z forward). window.a4dReport is what the browser test drives and reads.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const report = (window.a4dReport = { ready: false, errors: [], timings_ms: {} });
const mark = (name) => { report.timings_ms[name] = Math.round(performance.now()); };
mark('script');
const data = JSON.parse(document.getElementById('a4d-data').textContent);
mark('data');
const $ = (id) => document.getElementById(id);

function fail(message) {
  report.errors.push(message);
  console.error(message);
  const box = $('problems');
  box.hidden = false;
  box.textContent = (box.textContent ? box.textContent + ' · ' : '') + message;
}

// --- labels and colours ---------------------------------------------------------------------
// One colour per (object, AOI) label, the same in every view.
const PALETTE = ['#4e79a7', '#f28e2b', '#59a14f', '#e15759', '#76b7b2', '#edc948', '#b07aa1', '#ff9da7', '#9c755f', '#86bcb6',
  '#d37295', '#8cd17d', '#b6992d', '#499894', '#fabfd2', '#79706e', '#d4a6c8', '#f1ce63', '#a0cbe8', '#ffbe7d'];
const labels = data.labels;
const labelName = (i) => (i < 0 ? 'nothing' : labels[i].aoi ? `${labels[i].object} / ${labels[i].aoi}` : labels[i].object);
const labelColour = (i) => (i < 0 ? '#c8ccd2' : PALETTE[i % PALETTE.length]);
const STATUS_COLOURS = { tracked: '#59a14f', lost: '#e15759', blank: '#9aa0a8', not_located: '#b07aa1', undecodable: '#333333' };
const SOURCE_COLOURS = { tracked: '#59a14f', imu_bridged: '#edc948', imu_only: '#f28e2b', none: '#e15759' };
const SAMPLE_COLOURS = { miss: '#e8a0a0', invalid_gaze: '#e3e5e8', no_pose: '#9aa0a8', outside_image: '#cfc3e3', malformed: '#333333' };

// --- time -----------------------------------------------------------------------------------
function upperBound(times, t) {  // first index with times[i] > t
  let lo = 0, hi = times.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid + 1; else hi = mid;
  }
  return lo;
}

// A pose track (t[], pose[7 n]) at time t: linear and spherical between the two samples around
// it when they are at most maxGap apart; null in a gap or outside the track.
function poseAt(track, t, maxGap) {
  const times = track.t, n = times.length;
  if (n === 0) return null;
  const i = upperBound(times, t);
  const at = (k) => ({ p: new THREE.Vector3(...track.pose.slice(7 * k, 7 * k + 3)), q: new THREE.Quaternion(...track.pose.slice(7 * k + 3, 7 * k + 7)) });
  if (i > 0 && Math.abs(times[i - 1] - t) < 1e-6) return at(i - 1);
  if (i === 0 || i === n) return null;
  const t0 = times[i - 1], t1 = times[i];
  if (t1 - t0 > maxGap) return null;
  const a = at(i - 1), b = at(i), s = (t - t0) / (t1 - t0);
  return { p: a.p.lerp(b.p, s), q: a.q.slerp(b.q, s) };
}

const summary = data.summary || {};
const isRun = data.kind === 'run';
const isJoint = data.kind === 'joint';  // several wearers on one clock: their paths, scarfs and episodes
const WEARER_COLOURS = ['#ffffff', '#ffd23f', '#7fd1ff', '#ff8fb1', '#b6f28e'];
const EPISODE_COLOURS = { mutual_gaze: '#e15759', joint_attention: '#4e79a7' };
const maxPoseGap = Math.max(2 * ((summary.settings && summary.settings.max_pose_gap_s) || 0.25), 0.1);
let duration = 1;
if (isRun) {
  duration = Math.max(summary.recording_duration_s || 0, data.frames.t.length ? data.frames.t[data.frames.t.length - 1] : 0, 1e-3);
} else if (isJoint) {
  duration = Math.max(1e-3, ...data.wearers.map((w) => (w.samples.t.length ? w.samples.t[w.samples.t.length - 1] : 0)));
} else if (data.fixations) {
  duration = Math.max(1e-3, ...data.fixations.end.filter(Number.isFinite));
}
let now = 0;
const listeners = [];
function setTime(t, fromVideo = false) {
  now = Math.min(Math.max(t, 0), duration);
  const video = $('video');
  if (!fromVideo && isRun && data.video && video.readyState > 0) video.currentTime = now;
  $('clock').textContent = isRun || isJoint ? `${now.toFixed(3)} s` : '';
  for (const listener of listeners) listener(now);
}
report.seek = (t) => setTime(t);
report.time = () => now;
report.duration = duration;

// --- the header and the run ----------------------------------------------------------------
function header() {
  if (isRun) {
    $('title').textContent = `Recording ${summary.recording || ''}`;
    const rate = summary.tracking_success_rate !== undefined ? `${(100 * summary.tracking_success_rate).toFixed(1)} % of frames tracked` : '';
    $('subtitle').textContent = `${summary.format || ''} · ${(summary.recording_duration_s || 0).toFixed(1)} s · ${rate} · ${summary.gaze_samples || 0} gaze samples · state ${summary.state}`;
  } else if (isJoint) {
    const joint = summary.joint_recording || {};
    $('title').textContent = `Joint recording ${joint.id || ''}`;
    $('subtitle').textContent = `${data.wearers.length} wearers · ${summary.episodes || 0} episodes of mutual gaze and joint attention · clocks met by ${
      joint.sync_event ? `the event "${joint.sync_event}"` : 'given offsets'}`;
  } else {
    $('title').textContent = `Study ${summary.study || ''}`;
    $('subtitle').textContent = `${summary.recordings_aggregated} of ${summary.recordings_total} recordings aggregated, ${summary.participants_aggregated} participants`;
  }
  const warnings = isRun || isJoint ? summary.warnings || [] : summary.not_aggregated || [];
  const items = [];
  const add = (name, value) => items.push(`<div><span>${name}</span> ${value}</div>`);
  const escape = (s) => String(s).replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]);
  if (isRun) {
    add('frames', `${summary.frames} (${summary.tracked_frames} tracked, ${summary.blank_frames} blank)`);
    add('localizer', `${escape(summary.localizer)} at width ${summary.tracking_width}`);
    add('map', `${summary.map_triangles} triangles`);
    add('gaze samples', `${summary.gaze_samples} in, ${summary.gaze_rows} rows out${summary.accounted ? ', all accounted for' : ', NOT all accounted for'}`);
    for (const [status, count] of Object.entries(summary.gaze_rows_by_status || {})) add(`· ${escape(status)}`, count);
    add('fixations', summary.fixations);
    add('attention', `${(summary.attention_attributed_s || 0).toFixed(2)} s on surfaces, ${(summary.attention_unattributed_s || 0).toFixed(2)} s on nothing`);
    if (summary.imu_samples) add('IMU', `${summary.imu_samples} samples, ${summary.filter_accepted} visual poses taken, ${summary.filter_rejected} rejected`);
    add('wall time', `${(summary.wall_time_s || 0).toFixed(1)} s, real-time factor ${(summary.real_time_factor || 0).toFixed(2)}`);
  } else if (isJoint) {
    for (const w of summary.wearers || []) {
      add(escape(w.name), `${escape(w.recording)}: clock ${escape(w.clock)}, offset ${Number(w.offset_s).toFixed(4)} s, ${w.tracked_frames} tracked frames`);
    }
    const set = summary.settings || {};
    add('episodes', `${summary.episodes || 0} (looks bridged over ${set.merge_gap_s} s, at least ${set.min_duration_s} s; joint attention within ${set.joint_attention_lag_s} s)`);
    add('joint clock', `${Number(summary.joint_start_s || 0).toFixed(2)} – ${Number(summary.joint_end_s || 0).toFixed(2)} s, every wearer recording`);
  } else {
    add('recordings', `${summary.recordings_aggregated} of ${summary.recordings_total} aggregated`);
    add('participants', summary.participants_aggregated);
    add('wall time', `${(summary.wall_time_s || 0).toFixed(1)} s over all recordings`);
  }
  const list = warnings.length ? `<ul>${warnings.map((w) => `<li>${escape(w)}</li>`).join('')}</ul>` : ' none';
  items.push(`<div class="warnings"><span>${isRun || isJoint ? 'warnings' : 'not aggregated'}</span>${list}</div>`);
  $('summary').innerHTML = items.join('');
  $('run-title').textContent = isRun ? 'The run' : isJoint ? 'The joint recording' : 'The study';
  $('files').innerHTML = data.files.map((f) => `<li><a href="${encodeURI(f.name)}">${escape(f.name)}</a> <span class="note">${(f.bytes / 1e6).toFixed(2)} MB</span></li>`).join('');
}

// --- tables ---------------------------------------------------------------------------------
// CSV as we write it (RFC 4180, quoted only when needed): records of fields.
function parseCsv(text) {
  const rows = [];
  let row = [], field = '', quoted = false;
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; ++i; } else if (c === '"') quoted = false; else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(field); field = ''; }
    else if (c === '\n') { row.push(field.replace(/\r$/, '')); rows.push(row); row = []; field = ''; }
    else field += c;
  }
  if (field !== '' || row.length) { row.push(field); rows.push(row); }
  return rows;
}

// A table of the CSV's text exactly as the file has it, sortable by any column (numbers as numbers).
function sortableTable(table, header, rows, extra = {}) {
  const head = document.createElement('thead'), body = document.createElement('tbody');
  const headRow = document.createElement('tr');
  const columns = extra.columns || header.map((name, index) => ({ name, index }));
  columns.forEach((column, c) => {
    const th = document.createElement('th');
    th.textContent = column.name;
    th.dataset.column = column.name;
    if (column.text) th.classList.add('text');
    th.addEventListener('click', () => sortBy(c));
    headRow.appendChild(th);
  });
  head.appendChild(headRow);
  const trs = rows.map((fields, r) => {
    const tr = document.createElement('tr');
    tr.dataset.row = r;
    for (const column of columns) {
      const td = document.createElement('td');
      td.dataset.column = column.name;
      if (column.html) td.innerHTML = column.html(fields, r); else td.textContent = fields[column.index];
      if (column.text) td.classList.add('text');
      tr.appendChild(td);
    }
    body.appendChild(tr);
    return { tr, fields };
  });
  let sorted = -1, up = true;
  function sortBy(c) {
    up = sorted === c ? !up : true;
    sorted = c;
    const column = columns[c];
    const key = (f) => (column.key ? column.key(f) : f[column.index]);
    const numeric = trs.every(({ fields }) => key(fields) === '' || Number.isFinite(Number(key(fields))));
    trs.sort((a, b) => {
      const x = key(a.fields), y = key(b.fields);
      if (numeric) {
        if (x === '' || y === '') return x === y ? 0 : x === '' ? 1 : -1;  // "none" last either way
        return (up ? 1 : -1) * (Number(x) - Number(y));
      }
      return (up ? 1 : -1) * String(x).localeCompare(String(y));
    });
    for (const { tr } of trs) body.appendChild(tr);
    headRow.querySelectorAll('th').forEach((th, k) => {
      th.classList.toggle('sorted-up', k === c && up);
      th.classList.toggle('sorted-down', k === c && !up);
    });
  }
  table.replaceChildren(head, body);
}

function labelIndexOf(object, aoi) {
  return labels.findIndex((l) => l.object === object && l.aoi === (aoi === '*' ? '' : aoi));
}

function swatch(colour) { return `<span class="swatch" style="background:${colour}"></span>`; }

// A joint recording's numbers: social_metrics.csv per ordered pair, bars of one of its metrics,
// and every episode of social_episodes.csv.
function socialNumbers() {
  const [header = [], ...rows] = parseCsv(data.social_metrics_csv || '');
  const col = (name) => header.indexOf(name);
  const textColumns = ['joint_recording', 'looker', 'looked_at', 'kind', 'first', 'second', 'leader', 'object', 'aoi'];
  sortableTable($('aoi-table'), header, rows, { columns: header.map((name, index) => ({ name, index, text: textColumns.includes(name) })) });
  $('numbers-title').textContent = 'Looks at each other, mutual gaze, joint attention (social_metrics.csv, social_episodes.csv)';
  const metrics = [
    { name: 'time on the other\'s face', column: 'face_look_total_ms' },
    { name: 'mutual gaze', column: 'mutual_gaze_total_ms' },
    { name: 'joint attention', column: 'joint_attention_total_ms' },
    { name: 'time to first face look', column: 'time_to_first_face_look_ms' },
  ].filter((m) => col(m.column) >= 0);
  const names = rows.map((f) => `${f[col('looker')]} → ${f[col('looked_at')]}`);
  const x = names.map((_, i) => i);
  const select = document.createElement('select');
  select.id = 'bar-metric';
  select.innerHTML = metrics.map((m, i) => `<option value="${i}">${m.name}</option>`).join('');
  const holder = document.createElement('div');
  const [episodeHeader = [], ...episodeRows] = parseCsv(data.social_episodes_csv || '');
  const episodes = document.createElement('table');
  episodes.id = 'episodes-table';
  episodes.className = 'sortable';
  $('dwell-chart').replaceChildren(document.createTextNode('bars: '), select, holder);
  $('aoi-table').after(episodes);
  sortableTable(episodes, episodeHeader, episodeRows, { columns: episodeHeader.map((name, index) => ({ name, index, text: textColumns.includes(name) })) });
  let chart = null;
  function bars() {
    const m = metrics[Number(select.value)];
    const values = rows.map((f) => (f[col(m.column)] === '' ? null : Number(f[col(m.column)]) / 1000));
    if (chart) chart.destroy();
    chart = new uPlot({
      width: $('dwell-chart').clientWidth || 900, height: 240,
      scales: { x: { time: false, range: [-0.6, Math.max(names.length - 0.4, 0.6)] }, y: { range: (u, min, max) => [0, Math.max(max, 1e-3) * 1.08] } },
      axes: [{ splits: () => x, values: (u, splits) => splits.map((i) => names[i] ?? ''), gap: 4 }, { label: 's' }],
      series: [{}, { label: `${m.name} (s)`, fill: '#4e79a7', stroke: '#4e79a7', paths: uPlot.paths.bars({ size: [0.6, 60] }), points: { show: false } }],
      legend: { show: true },
      cursor: { drag: { x: false, y: false } },
    }, [x, values], holder);
    report.barChart = { metric: m.column, values };
  }
  select.addEventListener('change', bars);
  bars();
  report.episodes = episodeRows.length;
}

function numbers() {
  if (isJoint) return socialNumbers();
  const csv = parseCsv(isRun ? data.aoi_metrics_csv : data.aoi_metrics_summary_csv || '');
  if (csv.length === 0) { $('numbers').hidden = true; return; }
  const [header, ...rows] = csv;
  const col = (name) => header.indexOf(name);
  const objectColumn = col('object'), aoiColumn = col('aoi');
  const columns = header.map((name, index) => ({ name, index, text: ['object', 'aoi', 'group_by', 'group'].includes(name) }));
  columns.unshift({ name: '', index: -1, key: (f) => labelIndexOf(f[objectColumn], f[aoiColumn]),
    html: (f) => swatch(labelColour(labelIndexOf(f[objectColumn], f[aoiColumn]))) });
  sortableTable($('aoi-table'), header, rows, { columns });
  $('numbers-title').textContent = isRun ? 'AOIs and objects (aoi_metrics.csv)' : 'AOIs and objects over participants (aoi_metrics_summary.csv)';

  // One metric per row as bars, chosen above the chart (the study: the "all" rows' means).
  const suffix = isRun ? '' : '_mean';
  const metrics = [
    { name: 'dwell', column: 'total_fixation_duration_ms', unit: 's', scale: 1e-3 },
    { name: 'time to first fixation', column: 'time_to_first_fixation_ms', unit: 's', scale: 1e-3 },
    { name: 'fixation count', column: 'fixation_count', unit: 'fixations', scale: 1 },
    { name: 'visits', column: 'visits', unit: 'visits', scale: 1 },
    { name: 'time seen', column: 'percent_time_seen', unit: '% of the recording', scale: 1 },
  ].filter((m) => col(m.column + suffix) >= 0);
  const chosen = rows.filter((f) => isRun || f[col('group_by')] === 'all');
  const names = chosen.map((f) => (f[aoiColumn] === '*' ? f[objectColumn] : `${f[objectColumn]} / ${f[aoiColumn]}`));
  const colours = chosen.map((f) => labelColour(labelIndexOf(f[objectColumn], f[aoiColumn])));
  const x = names.map((_, i) => i);
  const select = document.createElement('select');
  select.id = 'bar-metric';
  select.innerHTML = metrics.map((m, i) => `<option value="${i}">${m.name}${isRun ? '' : ' (mean over participants)'}</option>`).join('');
  const holder = document.createElement('div');
  $('dwell-chart').replaceChildren(document.createTextNode('bars: '), select, holder);
  let chart = null;
  function bars() {
    const m = metrics[Number(select.value)];
    const values = chosen.map((f) => (f[col(m.column + suffix)] === '' ? null : Number(f[col(m.column + suffix)]) * m.scale));
    if (chart) chart.destroy();
    chart = new uPlot({
      width: $('dwell-chart').clientWidth || 900, height: 260,
      scales: { x: { time: false, range: [-0.6, Math.max(names.length - 0.4, 0.6)] }, y: { range: (u, min, max) => [0, Math.max(max, 1e-3) * 1.08] } },
      axes: [
        { splits: () => x, values: (u, splits) => splits.map((i) => names[i] ?? ''), rotate: names.length > 8 ? -30 : 0, size: names.length > 8 ? 90 : 40, gap: 4 },
        { label: m.unit },
      ],
      series: [{}, { label: `${m.name} (${m.unit})`, fill: '#4e79a7', stroke: '#4e79a7', paths: uPlot.paths.bars({ size: [0.6, 60] }), points: { show: false } }],
      legend: { show: true },
      cursor: { drag: { x: false, y: false } },
      // Each bar's label colour, as a strip under it.
      hooks: { draw: [(u) => {
        const h = 5 * devicePixelRatio, y = u.bbox.top + u.bbox.height - h;
        const w = Math.max(u.valToPos(0.3, 'x', true) - u.valToPos(0, 'x', true), 2);
        colours.forEach((c, i) => { u.ctx.fillStyle = c; u.ctx.fillRect(u.valToPos(i, 'x', true) - w, y, 2 * w, h); });
      }] },
    }, [x, values], holder);
    report.barChart = { metric: m.column + suffix, values };
  }
  select.addEventListener('change', bars);
  bars();
}

function recordingsTable() {
  if (isRun) return;
  $('recordings-panel').hidden = false;
  if (isJoint) {
    $('recordings-title').textContent = 'Wearers';
    const wearers = summary.wearers || [];
    const rows = wearers.map((w, i) => [w.name, w.recording, w.clock, Number(w.offset_s).toFixed(4), w.tracked_frames, data.wearers[i] ? data.wearers[i].report || '' : '']);
    const header = ['wearer', 'recording', 'clock', 'offset s', 'tracked frames', 'report'];
    const columns = header.map((name, index) => ({ name, index, text: index < 3 || index === 5 }));
    columns[0].html = (f, r) => `${swatch(WEARER_COLOURS[r % WEARER_COLOURS.length])}${f[0]}`;
    columns[5].html = (f) => (f[5] ? `<a href="${encodeURI(f[5])}">their gaze with the others</a>` : '');
    sortableTable($('recordings-table'), header, rows, { columns });
    return;
  }
  const entries = summary.recordings || [];
  const rows = entries.map((e, i) => [e.participant, e.recording, Object.entries(e.labels || {}).map(([k, v]) => `${k}=${v}`).join(' '), e.state,
    e.tracking_success_rate === undefined ? '' : (100 * e.tracking_success_rate).toFixed(1), e.gaze_samples ?? '', e.fixations ?? '',
    e.recording_duration_s === undefined ? '' : e.recording_duration_s.toFixed(1), data.recording_reports[i] || '']);
  const header = ['participant', 'recording', 'labels', 'state', 'tracked %', 'gaze samples', 'fixations', 'duration s', 'report'];
  const columns = header.map((name, index) => ({ name, index, text: index < 4 || index === 8 }));
  columns[8].html = (f) => (f[8] ? `<a href="${encodeURI(f[8])}">report</a>` : '');
  sortableTable($('recordings-table'), header, rows, { columns });
}

// --- the timeline ---------------------------------------------------------------------------
// uPlot draws the time axis and the tracker's final NID per frame; under it, rows of runs drawn
// on its canvas: what each gaze sample hit, the fixations, each sample's pose source, each
// frame's tracking status (a run); the fixations of each recording, one row each (a study).
function runsOf(times, values, end) {  // [start, end, value] of equal consecutive values
  const runs = [];
  for (let i = 0; i < times.length; ++i) {
    const next = i + 1 < times.length ? times[i + 1] : end;
    const last = runs[runs.length - 1];
    if (last && last[2] === values[i] && Math.abs(last[1] - times[i]) < 0.5) last[1] = next;
    else runs.push([times[i], next, values[i]]);
  }
  return runs;
}

function timeline() {
  const rows = [];  // {name, runs: [[t0, t1, colour]]}
  let legend = '';
  if (isRun) {
    const s = data.samples;
    const sampleColour = s.t.map((_, i) => {
      const status = s.status_names[s.status[i]];
      return status === 'hit' ? labelColour(s.label[i]) : SAMPLE_COLOURS[status] || '#999';
    });
    // A sample stands for its time up to the next one, at most 0.1 s.
    const sampleRuns = runsOf(s.t, sampleColour, duration).map(([a, b, c]) => [a, Math.min(b, a + Math.max(0.1, b - a)), c]);
    rows.push({ name: 'gaze on', runs: sampleRuns });
    rows.push({ name: 'fixations', runs: data.fixations.start.map((t, i) => [t, data.fixations.end[i], labelColour(data.fixations.label[i])]) });
    rows.push({ name: 'pose source', runs: runsOf(s.t, s.pose_source.map((k) => SOURCE_COLOURS[s.pose_source_names[k]] || '#999'), duration) });
    const f = data.frames;
    rows.push({ name: 'tracking', runs: runsOf(f.t, f.status.map((k) => STATUS_COLOURS[f.status_names[k]] || '#999'), duration) });
    // The recording's events (sync port, annotations) as marks, their names in the legend.
    if (data.events && data.events.t.length) rows.push({ name: 'events', runs: data.events.t.map((t) => [t, t, '#1d2430']) });
    const seen = (names, colours) => names.filter((n) => colours[n]).map((n) => `<span>${swatch(colours[n])}${n.replace('_', ' ')}</span>`).join('');
    legend = `<b>pose source</b> ${seen(s.pose_source_names, SOURCE_COLOURS)} <b>tracking</b> ${seen(f.status_names, STATUS_COLOURS)} ` +
      `<b>gaze</b> ${seen(s.status_names.filter((n) => n !== 'hit'), SAMPLE_COLOURS)} <span>a colour per object / AOI (legend above)</span>`;
    if (data.events && data.events.t.length) {
      const names = [...new Set(data.events.name)];
      legend += ` <b>events</b> <span>${data.events.t.length}: ${names.slice(0, 8).map((n) => n.replace(/[&<>]/g, '')).join(', ')}${names.length > 8 ? ', …' : ''}</span>`;
    }
  } else if (isJoint) {
    // Each wearer's gaze, one scarf under the other; then the episodes between them.
    for (const w of data.wearers) {
      const s = w.samples;
      const colour = s.t.map((_, i) => {
        const status = s.status_names[s.status[i]];
        return status === 'hit' ? labelColour(s.label[i]) : SAMPLE_COLOURS[status] || '#999';
      });
      rows.push({ name: `${w.name} gaze on`, runs: runsOf(s.t, colour, duration).map(([a, b, c]) => [a, Math.min(b, a + Math.max(0.1, b - a)), c]) });
    }
    const [header = [], ...episodes] = parseCsv(data.social_episodes_csv || '');
    const col = (name) => header.indexOf(name);
    for (const kind of ['mutual_gaze', 'joint_attention']) {
      rows.push({ name: kind.replace('_', ' '), runs: episodes.filter((f) => f[col('kind')] === kind)
        .map((f) => [Number(f[col('start_s')]), Number(f[col('end_s')]), EPISODE_COLOURS[kind]]) });
    }
    legend = `<span>each wearer's gaze, a colour per object / AOI (legend above)</span> <b>episodes</b> ${
      Object.entries(EPISODE_COLOURS).map(([k, c]) => `<span>${swatch(c)}${k.replace('_', ' ')}</span>`).join('')}`;
  } else if (data.fixations) {
    const byRecording = new Map();
    data.fixations.recording.forEach((r, i) => {
      if (!byRecording.has(r)) byRecording.set(r, []);
      byRecording.get(r).push([data.fixations.start[i], data.fixations.end[i], labelColour(data.fixations.label[i])]);
    });
    for (const [name, runs] of byRecording) rows.push({ name, runs });
    legend = '<span>each recording\'s fixations, a colour per object / AOI</span>';
  }
  $('timeline-legend').innerHTML = legend;
  const rowHeight = 0.3;
  const top = isRun ? 1 : 0;  // a run's NID curve lives in [0, 1]; the rows below 0
  const rowCentre = (r) => -0.05 - rowHeight * r - rowHeight * 0.45;
  const ticks = [];
  if (isRun) ticks.push(0, 0.5, 1);
  rows.forEach((_, r) => ticks.push(rowCentre(r)));
  const tickName = (v) => {
    const r = rows.findIndex((_, k) => Math.abs(rowCentre(k) - v) < 1e-9);
    return r >= 0 ? rows[r].name : v.toFixed(1);
  };
  const bottom = -0.05 - rowHeight * rows.length;
  function drawRows(u) {
    const ctx = u.ctx;
    ctx.save();
    ctx.beginPath();
    ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
    ctx.clip();
    rows.forEach((row, r) => {
      const y0 = u.valToPos(-0.05 - rowHeight * r - 0.03, 'y', true), y1 = u.valToPos(-0.05 - rowHeight * (r + 1) + 0.03, 'y', true);
      for (const [a, b, colour] of row.runs) {
        const x0 = u.valToPos(a, 'x', true), x1 = u.valToPos(b, 'x', true);
        if (x1 < u.bbox.left || x0 > u.bbox.left + u.bbox.width) continue;
        ctx.fillStyle = colour;
        ctx.fillRect(x0, y0, Math.max(x1 - x0, devicePixelRatio * 2), y1 - y0);
      }
    });
    const x = isRun || isJoint ? u.valToPos(now, 'x', true) : -1;  // a study's rows have no common "now"
    ctx.strokeStyle = '#2f6fde';
    ctx.lineWidth = 2 * devicePixelRatio;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  }
  const x = isRun ? data.frames.t : [0, duration];
  const series = [{}];
  const values = [x];
  if (isRun) {
    series.push({ label: 'final NID (tracker)', stroke: '#5b6575', width: 1, spanGaps: false, points: { show: false } });
    values.push(data.frames.nid);
  }
  const width = $('timeline').clientWidth || 1200;
  const chart = new uPlot({
    width, height: (isRun ? 150 : 70) + (isRun ? 26 : 30) * rows.length,
    scales: { x: { time: false, range: [0, duration] }, y: { range: [bottom, top + 0.05] } },
    axes: [{ label: 'seconds' }, { splits: () => ticks, values: (u, splits) => splits.map(tickName), size: 110 }],
    series,
    legend: { show: isRun },
    hooks: { draw: [drawRows] },
  }, values, $('timeline'));
  report.timeline = chart;
  // A click (not a drag) seeks.
  let down = null;
  chart.over.addEventListener('mousedown', (e) => { down = [e.clientX, e.clientY]; });
  chart.over.addEventListener('mouseup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 3) return;
    setTime(chart.posToVal(e.offsetX, 'x'));
  });
  listeners.push(() => chart.redraw(false, false));
  // Where on the page a time is (for the browser test and for anyone scripting the page).
  report.timelinePagePoint = (t) => {
    const box = chart.over.getBoundingClientRect();
    return { x: box.left + chart.valToPos(t, 'x'), y: box.top + box.height * 0.5 };
  };
}

// --- the 3D world ---------------------------------------------------------------------------
function modelBuffer(index) {
  const text = $(`a4d-model-${index}`).textContent;
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text).buffer;
  const binary = atob(text), bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes.buffer;
}

async function world() {
  const canvas = $('canvas3d');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  const scene = new THREE.Scene();
  const background = new THREE.Color('#1f2430');
  scene.background = background;
  report.background = [0x1f, 0x24, 0x30];  // as the canvas shows it (sRGB)
  const camera = new THREE.PerspectiveCamera(50, 4 / 3, 0.02, 500);
  const controls = new OrbitControls(camera, canvas);
  // Above the head the map is cut away (the ceiling would hide the room); not from the wearer's view.
  const cut = new THREE.Plane(new THREE.Vector3(0, -1, 0), 0);
  renderer.clippingPlanes = [cut];
  const loader = new GLTFLoader();
  const pickable = [];  // meshes of the models
  const models = [];
  for (let i = 0; i < data.models.length; ++i) {
    const info = data.models[i];
    const buffer = modelBuffer(i);
    mark(`model ${i} decoded`);
    const gltf = await new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
    mark(`model ${i} parsed`);
    const root = new THREE.Group();
    root.add(gltf.scene);
    root.userData.model = info.name;
    // The baked heatmap over the base colour is the picture: shown unlit, as the ID pass sees it.
    // Faces as the file has them, but the map's seen from outside: front faces only, whatever its
    // materials say — a room's walls face inwards, so the near walls vanish and its inside shows
    // ("both sides" shows the rest; the wearer's view shows the map as the file has it).
    gltf.scene.traverse((node) => {
      if (!node.isMesh) return;
      const old = node.material;
      node.material = new THREE.MeshBasicMaterial({ map: old.map || null, color: old.color || 0xffffff, vertexColors: !!node.geometry.attributes.color,
        side: old.side, transparent: old.transparent, opacity: old.opacity, alphaTest: old.alphaTest });
      const association = gltf.parser.associations.get(node);
      node.userData.part = association && association.meshes !== undefined ? association.meshes : -1;
      node.userData.model = info.name;
      node.userData.side = old.side;
      node.userData.isMap = (isRun || isJoint) && i === 0;
      pickable.push(node);
    });
    const bones = new Map();
    if (info.joints) {
      // The skeletons' bones first: a mesh's node may share a joint's name.
      const skeletonBones = new Map();
      gltf.scene.traverse((node) => { if (node.isSkinnedMesh) for (const b of node.skeleton.bones) if (!skeletonBones.has(b.name)) skeletonBones.set(b.name, b); });
      for (const name of info.joints.names) {
        const sanitized = THREE.PropertyBinding.sanitizeNodeName(name);
        const bone = skeletonBones.get(sanitized) || gltf.scene.getObjectByName(sanitized);
        if (bone) bones.set(name, bone);
      }
    }
    scene.add(root);
    models.push({ info, root, bones });
  }
  report.modelCount = models.length;

  // Frame the map: from above one corner, looking at its centre.
  const box = new THREE.Box3();
  if (models.length) box.setFromObject(models[0].root);
  const centre = box.isEmpty() ? new THREE.Vector3() : box.getCenter(new THREE.Vector3());
  const size = box.isEmpty() ? 5 : box.getSize(new THREE.Vector3()).length();
  function homeView() {
    camera.position.copy(centre).add(new THREE.Vector3(0.45 * size, 0.55 * size, 0.6 * size));
    controls.target.copy(centre);
    controls.update();
  }
  homeView();
  {
    let top = -Infinity;
    for (let i = 1; isRun && i < data.frames.pose.length; i += 7) top = Math.max(top, data.frames.pose[i]);
    for (const w of isJoint ? data.wearers : []) for (let i = 1; i < w.path.pose.length; i += 7) top = Math.max(top, w.path.pose[i]);
    cut.constant = Number.isFinite(top) ? Math.min(top + 0.5, box.max.y - 0.01 * size) : box.max.y - 0.25 * (box.max.y - box.min.y);
  }

  // The head's path (broken where tracking was), the frustum, the gaze hits.
  const frames = isRun ? data.frames : null;
  // The heads' paths: the run's wearer, or every wearer of a joint recording in their colour.
  const tracks = isRun ? [{ t: frames.pose_t, pose: frames.pose }] : isJoint ? data.wearers.map((w) => w.path) : [];
  const track = tracks.length ? tracks[0] : { t: [], pose: [] };
  tracks.forEach((path, k) => {
    if (path.t.length < 2) return;
    const points = [];
    for (let i = 1; i < path.t.length; ++i) {
      if (path.t[i] - path.t[i - 1] > maxPoseGap) continue;
      points.push(...path.pose.slice(7 * (i - 1), 7 * (i - 1) + 3), ...path.pose.slice(7 * i, 7 * i + 3));
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    scene.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: WEARER_COLOURS[k % WEARER_COLOURS.length], transparent: true, opacity: 0.8 })));
  });
  report.pathCount = tracks.filter((path) => path.t.length > 1).length;
  const cam = summary.camera || { width: 4, height: 3, fx: 3, fy: 3, cx: 2, cy: 1.5 };
  const frustumLines = [];
  {
    const depth = 0.3, corner = (u, v) => [(u - cam.cx) / cam.fx * depth, (v - cam.cy) / cam.fy * depth, depth];
    const c = [corner(0, 0), corner(cam.width, 0), corner(cam.width, cam.height), corner(0, cam.height)];
    for (let k = 0; k < 4; ++k) frustumLines.push(0, 0, 0, ...c[k], ...c[k], ...c[(k + 1) % 4]);
  }
  const makeFrustum = (colour) => {
    const lines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: colour }));
    lines.geometry.setAttribute('position', new THREE.Float32BufferAttribute(frustumLines, 3));
    lines.visible = false;
    scene.add(lines);
    return lines;
  };
  const frustum = makeFrustum('#ffd23f');
  // A joint recording's other wearers: a frustum each, in their colour.
  const otherFrusta = tracks.slice(1).map((_, k) => makeFrustum(WEARER_COLOURS[(k + 1) % WEARER_COLOURS.length]));
  let hitTimes = [];
  let hitPoints = null, gazeRay = null;
  if (isRun) {
    const s = data.samples;
    const positions = new Float32Array(s.hit_point.length), colours = new Float32Array(s.hit_point.length);
    let k = 0;
    s.t.forEach((t, i) => {
      if (s.label[i] < 0) return;
      hitTimes.push(t);
      const colour = new THREE.Color(labelColour(s.label[i]));
      // 2 cm back towards the camera it was seen from: drawn on the surface, not inside a
      // scan's noise or a simplified copy's.
      const point = new THREE.Vector3(...s.hit_point.slice(3 * k, 3 * k + 3));
      const from = poseAt(track, t, maxPoseGap);
      if (from) point.add(from.p.clone().sub(point).setLength(0.02));
      positions.set(point.toArray(), 3 * k);
      colours.set([colour.r, colour.g, colour.b], 3 * k);
      ++k;
    });
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    hitPoints = new THREE.Points(geometry, new THREE.PointsMaterial({ size: 5, sizeAttenuation: false, vertexColors: true, depthTest: true }));
    scene.add(hitPoints);
    gazeRay = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]), new THREE.LineBasicMaterial({ color: '#ffd23f' }));
    gazeRay.visible = false;
    scene.add(gazeRay);
  }
  report.hitCount = hitTimes.length;

  // Where everything is at time t.
  const openCvToThree = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), Math.PI);  // y down, z forward → y up, z back
  let wearer = null;
  function place(t) {
    wearer = isRun || isJoint ? poseAt(track, t, maxPoseGap) : null;
    frustum.visible = !!wearer && !$('follow').checked;
    if (wearer) {
      frustum.position.copy(wearer.p);
      frustum.quaternion.copy(wearer.q);
    }
    otherFrusta.forEach((f, k) => {
      const pose = poseAt(tracks[k + 1], t, maxPoseGap);
      f.visible = !!pose;
      if (pose) { f.position.copy(pose.p); f.quaternion.copy(pose.q); }
    });
    for (const m of models.slice(isRun || isJoint ? 1 : 0)) {
      if (!m.info.trajectory) continue;
      const pose = poseAt(m.info.trajectory, t, 0.5);
      m.root.visible = !!pose;
      if (pose) {
        m.root.position.copy(pose.p);
        m.root.quaternion.copy(pose.q);
      }
      if (m.info.joints && m.bones.size) {
        const j = m.info.joints, i = Math.min(Math.max(upperBound(j.t, t), 1), j.t.length - 1);
        const s = j.t.length > 1 ? Math.min(Math.max((t - j.t[i - 1]) / (j.t[i] - j.t[i - 1]), 0), 1) : 0;
        const n = j.names.length;
        j.names.forEach((name, k) => {
          const bone = m.bones.get(name);
          if (!bone) return;
          const a = new THREE.Quaternion(...j.rotation.slice(4 * (n * (i - 1) + k), 4 * (n * (i - 1) + k) + 4));
          const b = new THREE.Quaternion(...j.rotation.slice(4 * (n * i + k), 4 * (n * i + k) + 4));
          bone.quaternion.copy(j.t.length > 1 ? a.slerp(b, s) : a);
        });
      }
    }
    if (hitPoints) hitPoints.geometry.setDrawRange(0, $('hits-so-far').checked ? upperBound(hitTimes, t) : hitTimes.length);
    // The latest hit within 0.1 s, with its ray from the camera.
    if (gazeRay) {
      const k = upperBound(hitTimes, t) - 1;
      gazeRay.visible = !!wearer && k >= 0 && t - hitTimes[k] < 0.1;
      if (gazeRay.visible) {
        const p = hitPoints.geometry.attributes.position;
        gazeRay.geometry.attributes.position.setXYZ(0, wearer.p.x, wearer.p.y, wearer.p.z);
        gazeRay.geometry.attributes.position.setXYZ(1, p.getX(k), p.getY(k), p.getZ(k));
        gazeRay.geometry.attributes.position.needsUpdate = true;
      }
    }
    const fromWearer = $('follow').checked;
    renderer.clippingPlanes = $('cut').checked && !fromWearer ? [cut] : [];
    for (const mesh of pickable) {
      const side = $('both-sides').checked ? THREE.DoubleSide : mesh.userData.isMap && !fromWearer ? THREE.FrontSide : mesh.userData.side;
      if (mesh.material.side !== side) { mesh.material.side = side; mesh.material.needsUpdate = true; }
    }
    if ($('follow').checked && wearer) {
      controls.enabled = false;
      camera.position.copy(wearer.p);
      camera.quaternion.copy(wearer.q).multiply(openCvToThree);
      camera.fov = THREE.MathUtils.radToDeg(2 * Math.atan(cam.height / 2 / cam.fy));
      camera.updateProjectionMatrix();
    } else {
      controls.enabled = true;
    }
  }

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * devicePixelRatio) || canvas.height !== Math.round(h * devicePixelRatio)) {
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
  }
  let frameCount = 0;
  function draw() {
    resize();
    renderer.render(scene, camera);
    ++frameCount;
  }
  controls.addEventListener('change', () => requestAnimationFrame(draw));
  listeners.push((t) => { place(t); draw(); });
  $('follow').addEventListener('change', () => {
    if (!$('follow').checked) { camera.fov = 50; camera.updateProjectionMatrix(); homeView(); }
    place(now);
    draw();
  });
  $('hits-so-far').addEventListener('change', () => { place(now); draw(); });
  $('both-sides').addEventListener('change', () => { place(now); draw(); });
  $('cut').addEventListener('change', () => { place(now); draw(); });
  window.addEventListener('resize', draw);

  // Click: name what is under the pointer (a click, not the end of an orbit).
  const raycaster = new THREE.Raycaster();
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const box = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - box.left) / box.width) * 2 - 1, -((e.clientY - box.top) / box.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hit = raycaster.intersectObjects(pickable.filter((m) => m.visible && isShown(m)), false)[0];
    showPicked(hit);
  });
  const isShown = (node) => { for (let n = node; n; n = n.parent) if (!n.visible) return false; return true; };

  report.projectToPage = (point) => {
    const v = new THREE.Vector3(...point).project(camera);
    const box = canvas.getBoundingClientRect();
    return { x: box.left + (v.x + 1) / 2 * box.width, y: box.top + (1 - v.y) / 2 * box.height, inFront: v.z < 1 };
  };
  report.frustumApex = () => (frustum.visible || $('follow').checked) && wearer ? wearer.p.toArray() : null;
  report.wearerAt = (t, k = 0) => { const w = tracks[k] ? poseAt(tracks[k], t, maxPoseGap) : null; return w ? w.p.toArray() : null; };
  report.modelAt = (name) => { const m = models.find((x) => x.info.name === name); return m && m.root.visible ? m.root.position.toArray() : null; };
  report.viewFromWearer = (on) => { $('follow').checked = on; $('follow').dispatchEvent(new Event('change')); };
  report.framesDrawn = () => frameCount;
  report.canvas = canvas;
  place(now);
  draw();
  mark('first draw');
  setTimeout(draw, 0);
}

// What a click found: the model, its part, the AOI there (from the gaze hits on that part) and
// the dwell aoi_metrics.csv gives them.
function showPicked(hit) {
  const card = $('picked');
  card.hidden = false;
  if (!hit) {
    card.innerHTML = 'nothing here';
    report.picked = { object: null };
    return;
  }
  const model = hit.object.userData.model, part = hit.object.userData.part;
  let aoi = '';
  if (isRun) {
    const s = data.samples, counts = new Map();
    let nearest = Infinity;
    for (let i = 0, k = 0; i < s.t.length; ++i) {
      if (s.label[i] < 0) continue;
      const l = labels[s.label[i]];
      if (l.object === model && s.part[i] === part) {
        if (model === 'map') {  // the map does not move: the nearest hit on this part names the AOI there
          const d = hit.point.distanceToSquared(new THREE.Vector3(...s.hit_point.slice(3 * k, 3 * k + 3)));
          if (d < nearest) { nearest = d; aoi = l.aoi; }
        } else counts.set(l.aoi, (counts.get(l.aoi) || 0) + 1);
      }
      ++k;
    }
    if (model !== 'map' && counts.size) aoi = [...counts.entries()].sort((a, b) => b[1] - a[1])[0][0];
  }
  const csv = parseCsv(data.aoi_metrics_csv || '');
  const [header = [], ...rows] = csv;
  const col = (name) => header.indexOf(name);
  const dwellName = isRun ? 'total_fixation_duration_ms' : 'total_fixation_duration_ms_mean';
  const dwellOf = (a) => {
    const row = rows.find((f) => f[col('object')] === model && f[col('aoi')] === a);
    return row ? `${(Number(row[col(dwellName)]) / 1000).toFixed(2)} s` : 'none';
  };
  const partName = hit.object.name || `part ${part}`;
  if (isJoint) {  // no AOI table here: each wearer's report has theirs
    const seen = data.models.find((m) => m.name === model);
    card.innerHTML = `<b data-role="object">${model}</b> · ${partName}${seen && seen.attention_of ? ` · attention of ${seen.attention_of} baked on it` : ''}`;
    report.picked = { object: model, aoi: '', part, point: hit.point.toArray() };
    return;
  }
  card.innerHTML = `<b data-role="object">${model}</b> · ${partName}<br>` + (aoi ? `AOI <b data-role="aoi">${aoi}</b>: dwell ${dwellOf(aoi)} · ` : '') +
    `${model} in all: dwell ${dwellOf('*')}`;
  report.picked = { object: model, aoi, part, point: hit.point.toArray() };
}

// --- the video --------------------------------------------------------------------------------
function video() {
  const v = $('video');
  if (!isRun || !data.video) {
    $('scene-video').hidden = true;
    return;
  }
  if (!data.video.plays_in_browsers) $('video-note').textContent = 'overlay.mp4 is not H.264: browsers do not play it (a4d process writes H.264 where ffmpeg is installed).';
  v.src = data.video.file;
  v.addEventListener('timeupdate', () => { if (Math.abs(v.currentTime - now) > 1e-3) setTime(v.currentTime, true); });
  v.addEventListener('seeked', () => setTime(v.currentTime, true));
  v.addEventListener('error', () => fail(`overlay.mp4 could not be played here (${v.error ? v.error.message || v.error.code : 'unknown error'})`));
  // While playing, follow the video every frame, not only at timeupdate's few per second.
  const follow = () => { if (!v.paused) { setTime(v.currentTime, true); requestAnimationFrame(follow); } };
  v.addEventListener('play', () => requestAnimationFrame(follow));
  report.video = v;
}

function legend() {
  $('legend').innerHTML = labels.map((l, i) => `<span>${swatch(labelColour(i))}${labelName(i)}</span>`).join('');
  const hidden = data.objects_not_shown || [];
  const notes = [];
  if (hidden.length) notes.push(`not shown (no trajectory in objects/): ${hidden.join(', ')}`);
  for (const m of data.models) {
    if (m.shown_triangles < m.triangles) notes.push(`${m.name} shown simplified: ${m.shown_triangles} of its ${m.triangles} triangles`);
    if (m.textures_resized) notes.push(`${m.name}: ${m.textures_resized} textures shown at 2048 px`);
  }
  $('not-shown').textContent = notes.join(' · ');
}

async function main() {
  try {
    header();
    legend();
    recordingsTable();
    numbers();
    timeline();
    mark('charts');
    video();
    if (data.models.length) await world(); else $('world').hidden = true;
    setTime(0);
  } catch (error) {
    fail(`report: ${error && error.message ? error.message : error}${error && error.stack ? ` (${error.stack.split('\n')[0]})` : ''}`);
  }
  report.ready = true;
}

main();
