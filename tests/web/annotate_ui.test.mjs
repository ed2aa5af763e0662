// End-to-end test of the annotator's browser UI (docs/annotator.md): Playwright (playwright-core
// from npm) drives Debian's Chromium headless against `handforge annotate serve`.
//   node annotate_ui.test.mjs HANDFORGE_BINARY WORK_DIR [--screenshots DIR]
// A synthetic 3-frame sequence and a small pose database are generated in WORK_DIR; every joint of
// frame 0 is clicked through the page at its true projected position (left click where the
// dataset marks it visible, right click where occluded); Fit; the fitted skeleton must lie within
// 10 mm (mean over the 21 joints) of the truth; Accept; the page and then the server (killed) are
// restarted and the annotation must still be there, in the engine's files too. Then undo / redo /
// drag / delete on frame 1, a stale save from a second client, and Track forward.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';
import { chromium } from 'playwright-core';

const [binary, workArg, ...rest] = process.argv.slice(2);
if (!binary || !workArg) {
  console.error('usage: node annotate_ui.test.mjs HANDFORGE_BINARY WORK_DIR [--screenshots DIR]');
  process.exit(2);
}
const shotsDir = rest[0] === '--screenshots' ? rest[1] : path.join(workArg, 'screenshots');
const work = path.resolve(workArg);
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
fs.mkdirSync(shotsDir, { recursive: true });

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}
function log(...a) { console.log('    ', ...a); }

// ---------- fixture: a synthetic capture with known truth ----------
const data = path.join(work, 'data');
const posedb = path.join(work, 'posedb.hfdb');
fs.writeFileSync(path.join(work, 'gen.json'), JSON.stringify({
  count: 3, seed: 3, camera: 'icvl', noise: 'none',
  sampling: {
    pose: { sampler: 'bending' },
    view: { mode: 'grid', pitch_deg: [-20, 20], yaw_deg: [-30, 30] },
    placement: { distance_m: [0.5, 0.55] },
    shape: { left_fraction: 0 },
    background: { probability: 1, gap_m: [0.15, 0.3] },
    sequence: { enabled: true, frames: 3 },
  },
}));
execFileSync(binary, ['generate', '--config', path.join(work, 'gen.json'), '--out', data, '--quiet'], { stdio: 'inherit' });
execFileSync(binary, ['posedb', 'build', '--count', '8192', '--seed', '2', '--out', posedb, '--quiet'], { stdio: 'inherit' });
const truth = fs.readFileSync(path.join(data, 'frames.jsonl'), 'utf8').trim().split('\n').map((l) => JSON.parse(l));

// ---------- the server ----------
function startServer(extra = []) {
  return new Promise((resolve, reject) => {
    const proc = spawn(binary, ['annotate', 'serve', '--data', data, '--posedb', posedb, '--port', '0', ...extra],
                       { stdio: ['ignore', 'pipe', 'inherit'] });
    const rl = readline.createInterface({ input: proc.stdout });
    const timer = setTimeout(() => reject(new Error('server did not print its URL in 60 s')), 60000);
    rl.on('line', (line) => {
      process.stdout.write(`     server: ${line}\n`);
      const m = line.match(/(http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) { clearTimeout(timer); resolve({ proc, url: m[1] }); }
    });
    proc.on('exit', (code) => reject(new Error(`server exited with ${code}`)));
  });
}
// The server answers the API only with this run's token (from its page) and, on changes, its Origin.
const tokens = new Map();
async function tokenOf(url) {
  if (!tokens.has(url)) {
    const html = await (await fetch(url)).text();
    tokens.set(url, html.match(/name="handforge-token" content="([0-9a-f]{32})"/)[1]);
  }
  return tokens.get(url);
}
async function api(url, method, p, body) {
  const headers = { 'X-Handforge-Token': await tokenOf(url), Origin: url.replace(/\/$/, '') };
  if (body) headers['Content-Type'] = 'application/json';
  const res = await fetch(url + p, { method, body: body && JSON.stringify(body), headers });
  return { status: res.status, body: await res.json() };
}
const mm = (a, b) => 1000 * Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

const userData = fs.mkdtempSync(path.join(os.tmpdir(), 'handforge-chromium-'));
let server = await startServer();
const context = await chromium.launchPersistentContext(userData, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1280, height: 800 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
try {
  const page = context.pages()[0] || (await context.newPage());
  page.on('pageerror', (e) => { console.log(`page error: ${e.message}`); failures++; });
  const ready = async () => { await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 }); };
  const saved = async () => { await page.waitForFunction(() => window.hf.pendingSaves === 0 && document.getElementById('save-state').dataset.state !== 'saving'); };
  const status = () => page.textContent('#frame-status');
  const current = () => page.getAttribute('#palette li.current', 'data-joint');

  await page.goto(server.url + '#00000000');
  await ready();
  check((await page.textContent('#frame-title')) === 'frame 00000000', 'the page opens frame 00000000');
  check((await page.locator('#frame-list li').count()) === 3, 'the frame list shows the 3 frames');
  check((await page.textContent('#progress-text')) === '0 / 3 accepted', 'progress reads 0 / 3 accepted');
  check((await current()) === '0', 'the palette starts at joint 0 (wrist)');

  // ---------- zoom onto the hand and pan (the clicks below go through the zoomed view) ----------
  const f0 = truth[0];
  {
    const [cu, cv] = f0.joints.uvd[9];  // middle MCP: the middle of the hand
    const [x, y] = await page.evaluate(([a, b]) => window.hf.imageToClient(a, b), [cu, cv]);
    const before = await page.evaluate(() => ({ ...window.hf.view }));
    await page.mouse.move(x, y);
    await page.mouse.wheel(0, -100);
    await page.mouse.wheel(0, -100);
    await page.waitForFunction((s) => window.hf.view.scale > 1.4 * s, before.scale);
    const zoomed = await page.evaluate(() => ({ ...window.hf.view }));
    const [x2, y2] = await page.evaluate(([a, b]) => window.hf.imageToClient(a, b), [cu, cv]);
    check(zoomed.scale > 1.4 * before.scale && Math.hypot(x2 - x, y2 - y) < 1.5,
          `the wheel zooms about the cursor (scale ${before.scale.toFixed(2)} -> ${zoomed.scale.toFixed(2)})`);
    const box = await page.locator('#view').boundingBox();  // its corner: no joint there
    const [px, py] = [box.x, box.y];
    await page.mouse.move(px + 40, py + 40);
    await page.mouse.down();
    await page.mouse.move(px + 55, py + 50);
    await page.mouse.move(px + 70, py + 60);
    await page.mouse.up();
    const panned = await page.evaluate(() => ({ ...window.hf.view }));
    check(Math.abs(panned.ox - zoomed.ox - 30) < 1 && Math.abs(panned.oy - zoomed.oy - 20) < 1 &&
          (await page.evaluate(() => window.hf.clicks.every((c) => c === null))), 'dragging on empty space pans (and places no joint)');
  }

  // ---------- click every joint at its true position ----------
  const clickJoint = async (u, v, visible) => {
    const [x, y] = await page.evaluate(([a, b]) => window.hf.imageToClient(a, b), [u, v]);
    await page.mouse.click(x, y, { button: visible ? 'left' : 'right' });
  };
  let order = true;
  for (let j = 0; j < 21; j++) {
    const [u, v] = f0.joints.uvd[j];
    await clickJoint(u, v, f0.joints.visible[j]);
    if (j < 20 && (await current()) !== String(j + 1)) order = false;
  }
  await saved();
  check(order, 'each click moves the palette to the next joint (fixed order)');
  const occluded = f0.joints.visible.filter((v) => !v).length;
  log(`${21 - occluded} joints clicked visible (left), ${occluded} occluded (right)`);
  let frame = (await api(server.url, 'GET', 'api/frames/00000000')).body;
  const names = (await api(server.url, 'GET', 'api/dataset')).body.joints;
  let clickErr = 0, kinds = true;
  for (const c of frame.clicks) {
    const j = names.indexOf(c.joint);
    clickErr = Math.max(clickErr, Math.hypot(c.u - f0.joints.uvd[j][0], c.v - f0.joints.uvd[j][1]));
    if (c.visible !== f0.joints.visible[j]) kinds = false;
  }
  check(frame.clicks.length === 21 && frame.status === 'clicked', `21 clicks saved, status 'clicked' (got ${frame.clicks.length}, ${frame.status})`);
  check(kinds, 'left clicks saved as visible, right clicks as occluded');
  check(clickErr < 0.6, `saved clicks within 0.6 px of the true projections (max ${clickErr.toFixed(2)} px)`);

  // ---------- fit ----------
  const t0 = Date.now();
  await page.click('#fit');
  await page.waitForFunction(() => ['fitted', 'flagged'].includes(document.getElementById('frame-status').textContent), null, { timeout: 120000 });
  log(`fit took ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  frame = (await api(server.url, 'GET', 'api/frames/00000000')).body;
  const errs = frame.annotation.xyz_m.map((p, j) => mm(p, f0.joints.xyz_m[j]));
  const mean = errs.reduce((a, b) => a + b, 0) / errs.length;
  log(`fitted skeleton vs truth: mean ${mean.toFixed(2)} mm, max ${Math.max(...errs).toFixed(2)} mm; energy ${frame.annotation.energy.total.toFixed(2)}`);
  check(mean < 10, `the fitted skeleton lies within 10 mm of the truth (mean ${mean.toFixed(2)} mm)`);
  check(frame.silhouette === true, 'the fit rendered a silhouette');
  await page.screenshot({ path: path.join(shotsDir, 'annotate_ui_fit.png') });

  // ---------- accept ----------
  await page.keyboard.press('a');
  await page.waitForFunction(() => document.getElementById('frame-status').textContent === 'accepted');
  await page.waitForFunction(() => document.getElementById('progress-text').textContent === '1 / 3 accepted', null, { timeout: 5000 }).catch(() => {});
  const progress = await page.textContent('#progress-text');
  check(progress === '1 / 3 accepted', `Accept (key A): progress reads 1 / 3 accepted (${progress})`);
  const accepted = (await api(server.url, 'GET', 'api/frames/00000000')).body;
  await page.click('#filters button[data-filter="accepted"]');
  const shown = await page.$$eval('#frame-list li', (lis) => lis.map((li) => li.dataset.id));
  await page.click('#filters button[data-filter="new"]');
  const shownNew = await page.$$eval('#frame-list li', (lis) => lis.map((li) => li.dataset.id));
  await page.click('#filters button[data-filter="all"]');
  check(shown.join() === '00000000' && shownNew.join() === '00000001,00000002', `the status filters show accepted: [${shown}], new: [${shownNew}]`);

  // ---------- reload the page, then kill and restart the server ----------
  await page.reload();
  await ready();
  check((await status()) === 'accepted' && (await page.locator('#palette li.none').count()) === 0,
        'after a page reload frame 00000000 is accepted with its 21 clicks');
  server.proc.kill('SIGKILL');
  await new Promise((r) => server.proc.once('exit', r));
  // The restarted server flags every fit (--max-depth-energy 0.5: a clean frame's depth term is
  // several mm/px), so that Track forward below has a flagged frame to stop at; flags do not change
  // the fits themselves.
  server = await startServer(['--max-depth-energy', '0.5']);
  await page.goto(server.url + '#00000000');
  await ready();
  const after = (await api(server.url, 'GET', 'api/frames/00000000')).body;
  check((await status()) === 'accepted', 'after killing and restarting the server the page shows frame 00000000 accepted');
  check(JSON.stringify(after.annotation) === JSON.stringify(accepted.annotation) && JSON.stringify(after.clicks) === JSON.stringify(accepted.clicks) &&
        after.version === accepted.version, 'the annotation, clicks and version survived the server being killed');
  const clicksFile = fs.readFileSync(path.join(data, 'annotate', 'clicks.jsonl'), 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const annFile = fs.readFileSync(path.join(data, 'annotate', 'annotations.jsonl'), 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  check(clicksFile.length === 1 && clicksFile[0].frame === '00000000' && clicksFile[0].clicks.length === 21, 'annotate/clicks.jsonl holds the 21 clicks (engine format)');
  check(annFile.length === 1 && annFile[0].frame === '00000000' && JSON.stringify(annFile[0].xyz_m) === JSON.stringify(accepted.annotation.xyz_m),
        'annotate/annotations.jsonl holds the fitted record (engine format)');

  // ---------- undo, redo, drag, delete on frame 1 ----------
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => document.getElementById('frame-title').textContent === 'frame 00000001');
  const nClicks = async () => (await api(server.url, 'GET', 'api/frames/00000001')).body.clicks;
  const [u1, v1] = truth[1].joints.uvd[0];
  await clickJoint(u1, v1, true);
  await saved();
  check((await nClicks()).length === 1, 'frame 1: a left click is saved at once');
  await page.keyboard.press('Control+z');
  await saved();
  check((await nClicks()).length === 0, 'Ctrl+Z undoes it (saved)');
  await page.keyboard.press('Control+Shift+z');
  await saved();
  check((await nClicks()).length === 1, 'Ctrl+Shift+Z redoes it (saved)');
  {
    const [x, y] = await page.evaluate(([a, b]) => window.hf.imageToClient(a, b), [u1, v1]);
    const [x2, y2] = await page.evaluate(([a, b]) => window.hf.imageToClient(a, b), [u1 + 10, v1 + 5]);
    await page.mouse.move(x, y);
    await page.mouse.down();
    await page.mouse.move((x + x2) / 2, (y + y2) / 2);
    await page.mouse.move(x2, y2);
    await page.mouse.up();
    await saved();
    const c = (await nClicks())[0];
    check(Math.abs(c.u - (u1 + 10)) < 0.6 && Math.abs(c.v - (v1 + 5)) < 0.6, `dragging the joint moves it (now ${c.u}, ${c.v})`);
  }
  // A second client saves the same frame behind the page's back: the page's next save is refused.
  const other = (await api(server.url, 'GET', 'api/frames/00000001')).body;
  const otherSave = await api(server.url, 'PUT', 'api/frames/00000001/clicks', { version: other.version, clicks: [] });
  check(otherSave.status === 200, 'a second client saves frame 1');
  await page.click('#palette li[data-joint="5"]');
  const [u5, v5] = truth[1].joints.uvd[5];
  await clickJoint(u5, v5, true);
  await saved();
  const msg = await page.textContent('#message');
  check(/version/.test(msg) && (await nClicks()).length === 0, `the page's stale save is refused with a message ("${msg.slice(0, 90)}...")`);
  check((await page.locator('#palette li.none').count()) === 21, 'the page reloaded the frame as the other client left it');

  // ---------- track forward from frame 0: stops at the next flagged frame and jumps there ----------
  await page.click('#frame-list li[data-id="00000000"]');
  await page.waitForFunction(() => document.getElementById('frame-title').textContent === 'frame 00000000');
  await page.keyboard.press('t');
  await page.waitForFunction(() => window.hf.job && window.hf.job.kind === 'track' && ['done', 'failed', 'cancelled'].includes(window.hf.job.state),
                             null, { timeout: 180000 });
  const job = await page.evaluate(() => window.hf.job);
  log(`track forward: ${job.state}, ${job.message}`);
  check(job.state === 'done' && job.fitted.join() === '00000001' && job.next_flagged === '00000001',
        `Track forward (key T) fitted frame 1 and stopped there, flagged (fitted: ${job.fitted.join(', ')}; next flagged: ${job.next_flagged})`);
  await page.waitForFunction(() => document.getElementById('frame-title').textContent === 'frame 00000001', null, { timeout: 10000 })
    .then(() => check(true, 'the page jumped to the flagged frame 00000001'), () => check(false, 'the page jumped to the flagged frame 00000001'));
  check((await status()) === 'flagged', 'frame 00000001 shows as flagged');
  const list = (await api(server.url, 'GET', 'api/frames')).body;
  log(`statuses after tracking: ${list.frames.map((f) => `${f.id} ${f.status}`).join(', ')}`);
  const f1 = (await api(server.url, 'GET', 'api/frames/00000001')).body;
  const trackErrs = f1.annotation.xyz_m.map((p, j) => mm(p, truth[1].joints.xyz_m[j]));
  log(`tracked frame 1 vs truth: mean ${(trackErrs.reduce((a, b) => a + b, 0) / 21).toFixed(2)} mm (source ${f1.annotation.source})`);
  await page.keyboard.press('Shift+Tab');  // keys work wherever the focus is
  await page.click('#frame-list li[data-id="00000000"]');
  await page.waitForFunction(() => document.getElementById('frame-title').textContent === 'frame 00000000');
  await page.keyboard.press('g');
  await page.waitForFunction(() => document.getElementById('frame-title').textContent === 'frame 00000001', null, { timeout: 10000 })
    .then(() => check(true, 'G goes to the next flagged frame'), () => check(false, 'G goes to the next flagged frame'));
  await page.screenshot({ path: path.join(shotsDir, 'annotate_ui_track.png') });
  await page.keyboard.press('?');
  await page.screenshot({ path: path.join(shotsDir, 'annotate_ui_help.png') });
  await page.keyboard.press('Escape');
} catch (e) {
  console.log(`FAIL ${e.stack || e}`);
  failures++;
} finally {
  await context.close();
  server.proc.kill('SIGTERM');
  fs.rmSync(userData, { recursive: true, force: true });
}
console.log(failures ? `${failures} check(s) failed` : 'all browser checks passed');
process.exit(failures ? 1 : 0);
