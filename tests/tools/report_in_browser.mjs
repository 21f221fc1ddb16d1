// Opens a report.html in Debian's Chromium, headless, or Firefox ESR (under xvfb-run: headless
// Firefox makes no WebGL context without a display), through puppeteer-core (scripts/setup pins
// it into .tools/), and checks what a researcher would see:
//   node report_in_browser.mjs FOLDER [--screenshot FILE.png [--full-page] [--at SECONDS]] [--browser chromium|firefox] [--executable PATH]
// FOLDER holds report.html and the outputs it was written from (an a4d process or a4d study
// output folder). Checks, each printed as it passes; exit 1 at the first failure:
//   - the page loads with no console error, no page error and no request outside FOLDER
//     (file:// inside it, data: and blob: URLs only);
//   - the 3D canvas is not blank: pixels read back differ from the background;
//   - the AOI table's figures are aoi_metrics.csv's (aoi_metrics_summary.csv's for a study), cell
//     for cell, and the bars of every metric the file's figures;
//   - a run: clicking the timeline at a time moves the video's currentTime (where there is an
//     overlay) and the camera frustum to that time (the frustum where tracking.csv has the camera
//     then; none where no frame was tracked); clicking the 3D view, seen from the wearer, where
//     gaze_hits.csv has hits names their objects (where it has any);
//   - a study: one row per recording, each finished one linking its own report.html;
//   - a joint recording (OUT/joint/ID): social_metrics.csv's figures in the table and the bars,
//     one episode row per line of social_episodes.csv, one row per wearer linking their report,
//     every wearer's path drawn, and a timeline click placing each wearer's frustum where their
//     trajectory.tum has them at that time on the joint clock, and each wearer's figure.
// Prints the time from navigation to the page being ready (a figure, never a pass/fail check).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const modules = path.resolve(here, '../../.tools/node_modules');
const { default: puppeteer } = await import(pathToFileURL(path.join(modules, 'puppeteer-core/lib/esm/puppeteer/puppeteer-core.js')).href);

const args = process.argv.slice(2);
const folder = path.resolve(args[0] || '');
const option = (name) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : undefined; };
const screenshot = option('--screenshot');
const browserName = option('--browser') || 'chromium';
const executable = option('--executable') || (browserName === 'firefox' ? '/usr/bin/firefox-esr' : '/usr/bin/chromium');

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}
const pass = (message) => console.log(`ok: ${message}`);
if (!fs.existsSync(path.join(folder, 'report.html'))) fail(`${folder}/report.html does not exist`);
if (!fs.existsSync(executable)) fail(`${executable} does not exist (Debian package ${browserName === 'firefox' ? 'firefox-esr' : 'chromium'})`);

function parseCsv(text) {  // RFC 4180, as the project writes it
  const rows = [];
  let row = [], field = '', quoted = false;
  for (let i = 0; i < text.length; ++i) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; ++i; } else if (c === '"') quoted = false; else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { row.push(field); field = ''; }
    else if (c === '\n') { row.push(field); rows.push(row); row = []; field = ''; }
    else field += c;
  }
  if (field !== '' || row.length) { row.push(field); rows.push(row); }
  return rows;
}
const table = (name) => {
  const [header, ...rows] = parseCsv(fs.readFileSync(path.join(folder, name), 'utf8'));
  return { header, rows, col: (c) => header.indexOf(c) };
};

const study = fs.existsSync(path.join(folder, 'study_summary.json'));
const joint = fs.existsSync(path.join(folder, 'joint_summary.json'));
const browser = await puppeteer.launch(browserName === 'firefox'
  // Headless Firefox 153 creates no WebGL context without a display: run it under xvfb-run
  // (Debian package xvfb), where it draws with Mesa's llvmpipe.
  ? { browser: 'firefox', executablePath: executable, headless: !process.env.DISPLAY, extraPrefsFirefox: { 'webgl.force-enabled': true } }
  : {
    executablePath: executable,
    headless: true,
    // --no-sandbox: CI runs as root, where Chromium's sandbox will not start. SwiftShader: WebGL
    // on the CPU, as a machine without a GPU has it.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--mute-audio'],
  });
const timer = setTimeout(() => { console.error('FAIL: the browser test did not finish in 240 s'); browser.process()?.kill('SIGKILL'); process.exit(1); }, 240000);
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const problems = [];
  page.on('console', (message) => { if (message.type() === 'error') problems.push(`console error: ${message.text()}`); });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  const inside = pathToFileURL(folder).href + '/';
  const requests = [];
  page.on('request', (request) => {
    const url = request.url();
    requests.push(url);
    if (!(url.startsWith(inside) || url.startsWith('data:') || url.startsWith('blob:'))) problems.push(`a request outside the folder: ${url}`);
  });
  const started = Date.now();
  await page.goto(pathToFileURL(path.join(folder, 'report.html')).href, { waitUntil: 'load', timeout: 120000 });
  await page.waitForFunction(() => window.a4dReport && window.a4dReport.ready, { timeout: 120000 });
  const readyMs = Date.now() - started;
  const errors = await page.evaluate(() => window.a4dReport.errors);
  if (errors.length) fail(`the page reported: ${errors.join('; ')}`);
  if (problems.length) fail(problems.join('; '));
  const timings = await page.evaluate(() => ({ ...window.a4dReport.timings_ms, ...Object.fromEntries(performance.getEntriesByType('navigation').map((e) => [['responseEnd', Math.round(e.responseEnd)], ['domInteractive', Math.round(e.domInteractive)]]).flat()) }));
  console.log(`page timings (ms since navigation): ${JSON.stringify(timings)}`);
  console.log(`report ready in ${readyMs} ms (${(fs.statSync(path.join(folder, 'report.html')).size / 1e6).toFixed(1)} MB, ${requests.length} requests)`);
  pass('loads with no console error and no request outside the folder');

  // The 3D view is drawn: pixels unlike the background.
  const drawn = await page.evaluate(() => {
    const r = window.a4dReport, source = r.canvas;
    const copy = document.createElement('canvas');
    copy.width = source.width; copy.height = source.height;
    const context = copy.getContext('2d');
    context.drawImage(source, 0, 0);
    const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
    let differing = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      if (Math.abs(pixels[i] - r.background[0]) + Math.abs(pixels[i + 1] - r.background[1]) + Math.abs(pixels[i + 2] - r.background[2]) > 30) ++differing;
    }
    return { share: differing / (pixels.length / 4), models: r.modelCount };
  });
  if (!(drawn.share > 0.05)) fail(`the 3D canvas is blank: ${(100 * drawn.share).toFixed(2)} % of its pixels differ from the background`);
  pass(`3D canvas drawn: ${(100 * drawn.share).toFixed(1)} % of its pixels differ from the background (${drawn.models} models)`);

  // The AOI table holds the file's text, cell for cell.
  const csv = table(study ? 'aoi_metrics_summary.csv' : joint ? 'social_metrics.csv' : 'aoi_metrics.csv');
  const cells = await page.evaluate(() => [...document.querySelectorAll('#aoi-table tbody tr')]
    .sort((a, b) => Number(a.dataset.row) - Number(b.dataset.row))
    .map((tr) => Object.fromEntries([...tr.querySelectorAll('td')].map((td) => [td.dataset.column, td.textContent]))));
  if (cells.length !== csv.rows.length) fail(`the AOI table has ${cells.length} rows, the file ${csv.rows.length}`);
  csv.rows.forEach((row, r) => csv.header.forEach((name, c) => {
    if (cells[r][name] !== row[c]) fail(`AOI table row ${r} column ${name}: the page shows '${cells[r][name]}', the file has '${row[c]}'`);
  }));
  pass(`AOI table equals the file: ${csv.rows.length} rows × ${csv.header.length} columns`);

  // The bars of each metric are the file's figures (a study: its "all" rows).
  const shown = csv.rows.filter((row) => !study || row[csv.col('group_by')] === 'all');
  const metrics = await page.evaluate(() => [...document.querySelectorAll('#bar-metric option')].map((o) => o.value));
  for (const value of metrics) {
    const bars = await page.evaluate((v) => {
      const select = document.getElementById('bar-metric');
      select.value = v;
      select.dispatchEvent(new Event('change'));
      return window.a4dReport.barChart;
    }, value);
    const scale = bars.metric.endsWith('_ms') || bars.metric.includes('_ms_') ? 1e-3 : 1;
    shown.forEach((row, i) => {
      const text = row[csv.col(bars.metric)];
      const expected = text === '' ? null : Number(text) * scale;
      if (expected === null ? bars.values[i] !== null : Math.abs(bars.values[i] - expected) > 1e-9 * Math.max(1, Math.abs(expected)))
        fail(`bar ${i} of ${bars.metric}: the page draws ${bars.values[i]}, the file has '${text}'`);
    });
  }
  pass(`bar charts of ${metrics.length} metrics draw the file's figures`);

  if (joint) {
    const summary = JSON.parse(fs.readFileSync(path.join(folder, 'joint_summary.json'), 'utf8'));
    const episodes = table('social_episodes.csv');
    const episodeRows = await page.evaluate(() => document.querySelectorAll('#episodes-table tbody tr').length);
    if (episodeRows !== episodes.rows.length) fail(`the episodes table has ${episodeRows} rows, social_episodes.csv ${episodes.rows.length}`);
    const links = await page.evaluate(() => [...document.querySelectorAll('#recordings-table tbody tr')].map((tr) => {
      const a = tr.querySelector('a');
      return a ? a.getAttribute('href') : null;
    }));
    if (links.length !== summary.wearers.length) fail(`the wearers table has ${links.length} rows, the joint recording ${summary.wearers.length} wearers`);
    for (const w of summary.wearers) {
      const link = `${w.name}/report.html`;
      if (!links.includes(encodeURI(link)) || !fs.existsSync(path.join(folder, link))) fail(`no link to ${link}, or no such file`);
    }
    const paths = await page.evaluate(() => window.a4dReport.pathCount);
    if (paths !== summary.wearers.length) fail(`${paths} paths drawn, ${summary.wearers.length} wearers`);
    pass(`${episodes.rows.length} episodes listed; ${links.length} wearers, each linked to their report; ${paths} paths drawn`);
    // A time every wearer was tracked at: each frustum where that wearer's trajectory.tum has them.
    const tracks = summary.wearers.map((w) => fs.readFileSync(path.join(folder, w.name, 'trajectory.tum'), 'utf8').trim().split('\n')
      .filter((l) => !l.startsWith('#')).map((l) => l.trim().split(/\s+/).map(Number)).map((v) => [v[0] + w.offset_s, v[1], v[2], v[3]]));
    const positionAt = (track, t) => {
      const i = track.findIndex((v) => v[0] > t);
      if (i <= 0 || track[i][0] - track[i - 1][0] > 0.2) return null;
      const s = (t - track[i - 1][0]) / (track[i][0] - track[i - 1][0]);
      return [1, 2, 3].map((k) => track[i - 1][k] + (track[i][k] - track[i - 1][k]) * s);
    };
    const start = Math.max(...tracks.map((tr) => tr[0][0])), end = Math.min(...tracks.map((tr) => tr[tr.length - 1][0]));
    const target = start + 0.55 * (end - start);
    const point = await page.evaluate((t) => window.a4dReport.timelinePagePoint(t), target);
    await page.mouse.click(point.x, point.y);
    const now = await page.evaluate(() => window.a4dReport.time());
    if (Math.abs(now - target) > 0.05) fail(`clicking the timeline at ${target} s moved the report to ${now} s`);
    let worst = 0;
    for (let k = 0; k < tracks.length; ++k) {
      const expected = positionAt(tracks[k], now);
      const shownAt = await page.evaluate((t, i) => window.a4dReport.wearerAt(t, i), now, k);
      if (!expected) continue;
      if (!shownAt) fail(`no frustum of ${summary.wearers[k].name} at ${now} s, where their trajectory has them`);
      worst = Math.max(worst, Math.hypot(...expected.map((v, c) => v - shownAt[c])));
      const figure = await page.evaluate((name) => window.a4dReport.modelAt(name), summary.wearers[k].name);
      if (!figure) fail(`${summary.wearers[k].name}'s figure is not shown at ${now} s, where they were tracked`);
    }
    if (worst > 0.002) fail(`a wearer's frustum is ${worst} m from their tracked position`);
    pass(`timeline click at ${target.toFixed(3)} s: every wearer's frustum within ${(1000 * worst).toFixed(2)} mm of their trajectory, every figure shown`);
  } else if (study) {
    const summary = JSON.parse(fs.readFileSync(path.join(folder, 'study_summary.json'), 'utf8'));
    const links = await page.evaluate(() => [...document.querySelectorAll('#recordings-table tbody tr')].map((tr) => {
      const a = tr.querySelector('a');
      return a ? a.getAttribute('href') : null;
    }));
    if (links.length !== summary.recordings.length) fail(`the recordings table has ${links.length} rows, the study ${summary.recordings.length}`);
    summary.recordings.forEach((entry) => {
      if (entry.state !== 'finished') return;
      const link = `${entry.folder}/report.html`;
      if (!links.includes(encodeURI(link))) fail(`no link to ${link}`);
      if (!fs.existsSync(path.join(folder, link))) fail(`${link} does not exist`);
    });
    pass(`recordings table: ${links.length} rows, each finished recording linked to its report`);
  } else {
    // Seek by clicking the timeline; the video and the frustum follow.
    const tracking = table('tracking.csv');
    const tracked = tracking.rows.filter((f) => f[tracking.col('status')] === 'tracked');
    const poseOf = (f) => [0, 1, 2].map((k) => Number(f[tracking.col('tx') + k]));
    const video = fs.existsSync(path.join(folder, 'overlay.mp4'));
    // A tracked time, or where no frame was tracked (footage of another place), the middle frame.
    const frames = tracked.length ? tracked : tracking.rows;
    const target = Number(frames[Math.floor(frames.length * 0.6)][tracking.col('time_s')]);
    const before = await page.evaluate(() => window.a4dReport.frustumApex());
    const point = await page.evaluate((t) => window.a4dReport.timelinePagePoint(t), target);
    await page.mouse.click(point.x, point.y);
    if (video) await page.waitForFunction(() => window.a4dReport.video && !window.a4dReport.video.seeking && window.a4dReport.video.readyState >= 2, { timeout: 30000 });
    const after = await page.evaluate(() => ({ time: window.a4dReport.time(), video: window.a4dReport.video ? window.a4dReport.video.currentTime : null, apex: window.a4dReport.frustumApex() }));
    if (Math.abs(after.time - target) > 0.05) fail(`clicking the timeline at ${target} s moved the report to ${after.time} s`);
    if (video && Math.abs(after.video - after.time) > 0.002) fail(`the video is at ${after.video} s, the report at ${after.time} s`);
    const videoText = video ? `video at ${after.video.toFixed(3)} s` : 'no overlay.mp4';
    if (tracked.length) {
      if (!after.apex) fail(`no frustum at ${after.time} s, a tracked time`);
      // The camera where tracking.csv has it then (between its two frames around that time).
      const times = tracked.map((f) => Number(f[tracking.col('time_s')]));
      let i = times.findIndex((t) => t > after.time);
      if (i <= 0) i = times.length - 1;
      const s = Math.min(Math.max((after.time - times[i - 1]) / (times[i] - times[i - 1]), 0), 1);
      const a = poseOf(tracked[i - 1]), b = poseOf(tracked[i]);
      const expected = a.map((v, k) => v + (b[k] - v) * s);
      const off = Math.hypot(...expected.map((v, k) => v - after.apex[k]));
      if (off > 0.002) fail(`the frustum is ${off} m from the camera's tracked position at ${after.time} s`);
      if (before && Math.hypot(...before.map((v, k) => v - after.apex[k])) < 1e-3) fail('the frustum did not move');
      pass(`timeline click at ${target.toFixed(3)} s: report at ${after.time.toFixed(3)} s, ${videoText}, frustum ${(1000 * off).toFixed(2)} mm from the tracked camera`);
    } else {
      if (after.apex) fail(`a frustum at ${after.time} s, though tracking.csv has no tracked frame`);
      pass(`timeline click at ${target.toFixed(3)} s: report at ${after.time.toFixed(3)} s, ${videoText}, no frustum (no frame was tracked)`);
    }

    // Click where gaze_hits.csv has hits, seen from the wearer: the page names their objects.
    const hits = table('gaze_hits.csv');
    const h = (f, name) => f[hits.col(name)];
    const rows = hits.rows;
    // Hits in the middle of a run of five on the same object, posed by tracking: not on an edge.
    const candidates = [];
    for (let r = 2; r + 2 < rows.length; ++r) {
      const f = rows[r];
      if (h(f, 'status') !== 'hit' || h(f, 'pose_source') !== 'tracked') continue;
      if ([-2, -1, 1, 2].every((d) => h(rows[r + d], 'status') === 'hit' && h(rows[r + d], 'object') === h(f, 'object'))) candidates.push(f);
    }
    const objects = [...new Set(candidates.map((f) => h(f, 'object')))];
    const chosen = [];
    for (const object of objects) {
      const of = candidates.filter((f) => h(f, 'object') === object);
      for (const k of [0.2, 0.5, 0.8]) chosen.push(of[Math.floor(of.length * k)]);
    }
    const anyHit = rows.some((f) => h(f, 'status') === 'hit');
    if (chosen.length === 0 && anyHit) fail('gaze_hits.csv has hits, but none in a run of five tracked ones to click');
    await page.evaluate(() => window.a4dReport.viewFromWearer(true));
    for (const f of chosen) {
      const t = Number(h(f, 'time_s'));
      await page.evaluate((time) => window.a4dReport.seek(time), t);
      if (video) await page.waitForFunction(() => !window.a4dReport.video.seeking, { timeout: 30000 });
      const world = ['world_x_m', 'world_y_m', 'world_z_m'].map((name) => Number(h(f, name)));
      const pixel = await page.evaluate((p) => window.a4dReport.projectToPage(p), world);
      await page.mouse.click(pixel.x, pixel.y);
      const picked = await page.evaluate(() => ({ ...window.a4dReport.picked, text: document.getElementById('picked').textContent }));
      if (picked.object !== h(f, 'object')) fail(`at ${t} s the click on gaze_hits.csv's hit (${h(f, 'object')}) named '${picked.object}' (${picked.text})`);
      if (!picked.text.includes(h(f, 'object'))) fail(`the card says '${picked.text}', not naming ${h(f, 'object')}`);
      // On the map (it does not move) the AOI too: the nearest hit on the clicked part is this one.
      if (h(f, 'object') === 'map' && picked.aoi !== h(f, 'aoi')) fail(`at ${t} s the click on the map named AOI '${picked.aoi}', gaze_hits.csv has '${h(f, 'aoi')}'`);
    }
    if (chosen.length) pass(`clicks on ${chosen.length} gaze hits (${objects.join(', ')}) named their objects (and on the map their AOIs)`);
    else pass('no gaze hit to click: gaze_hits.csv has none');
    await page.evaluate(() => window.a4dReport.viewFromWearer(false));
  }
  if (problems.length) fail(problems.join('; '));
  if (screenshot) {
    const at = option('--at');  // seconds; default 40 % of the way
    await page.evaluate((t) => window.a4dReport.seek(t === null ? window.a4dReport.duration * 0.4 : t), at === undefined ? null : Number(at));
    await new Promise((resolve) => setTimeout(resolve, 500));
    await page.screenshot({ path: screenshot, fullPage: args.includes('--full-page') });
    pass(`screenshot: ${screenshot}`);
  }
} finally {
  clearTimeout(timer);
  await browser.close();
}
