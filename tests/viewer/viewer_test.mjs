// The viewer's browser test (docs/VIEWER.md): writes pages with `handplan
// view`, loads them in headless Chromium (Debian's, software WebGL), takes
// screenshots of the canvas at the path's start and end with the page's fixed
// camera, and checks from the pixels that the robot and every obstacle are
// drawn inside their bounding boxes projected here, independently of three.js,
// from the page's own data; that the two frames differ where the robot moved
// and nowhere else; that a rejected path shows its first contact in red; that
// a hostile obstacle name stays text; and that no page logged a JavaScript error.
//   node viewer_test.mjs --handplan BIN --source DIR --out DIR
// Exit 0 passed, 1 failed, 77 skipped (no Chromium or no playwright-core).
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';

const SKIP = 77;
const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const handplan = args.handplan, source = args.source, out = args.out;
const chromiumPath = process.env.HANDPLAN_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.log(`SKIP: no Chromium at ${chromiumPath} (Debian package chromium; tools/run_tests.sh installs it)`);
  process.exit(SKIP);
}
const playwrightEntry = path.join(source, 'tools/viewer/node_modules/playwright-core/index.mjs');
if (!fs.existsSync(playwrightEntry)) {
  console.log(`SKIP: no playwright-core at ${playwrightEntry} (tools/setup.sh runs npm ci in tools/viewer)`);
  process.exit(SKIP);
}
const { chromium } = await import(pathToFileURL(playwrightEntry).href);

let failures = 0;
let checks = 0;
function check(ok, what) {
  checks += 1;
  if (!ok) failures += 1;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
}

// ---- pages ---------------------------------------------------------------------
fs.mkdirSync(out, { recursive: true });
const run = (argv) => execFileSync(handplan, argv, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
const scenario = path.join(source, 'config/scenarios/iros09-scenario1.json');
const result = path.join(out, 'plan.json');
run(['plan', scenario, '--seed', '1', '--out', result]);
const planPage = path.join(out, 'plan.html');
run(['view', scenario, result, '-o', planPage]);

// A hostile obstacle name, and a path the validator rejects (start straight to
// goal: the scenario's direct motion hits the thin bar).
// (Names hold at most 31 bytes.)
const hostileName = '</script><img src onerror=X=1>&';
const separatorName = 'bar\u2028<b>\u2029</b>';
const doc = JSON.parse(fs.readFileSync(scenario, 'utf8'));
doc.obstacles[1].name = hostileName;
doc.obstacles[2].name = separatorName;
const hostileScenario = path.join(out, 'hostile-scenario.json');
fs.writeFileSync(hostileScenario, JSON.stringify(doc));
const planned = JSON.parse(fs.readFileSync(result, 'utf8'));
const straight = { ...planned, path: [planned.path[0], planned.path[planned.path.length - 1]] };
const straightResult = path.join(out, 'straight.json');
fs.writeFileSync(straightResult, JSON.stringify(straight));
const hostilePage = path.join(out, 'hostile.html');
run(['view', hostileScenario, straightResult, '-o', hostilePage]);
const startGoalPage = path.join(out, 'start-goal.html');
run(['view', scenario, '-o', startGoalPage]);

// ---- pixels --------------------------------------------------------------------
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('ascii', pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4); colorType = body[9];
      if (body[8] !== 8 || body[12] !== 0 || (colorType !== 6 && colorType !== 2)) throw new Error('unexpected PNG layout');
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    pos += 12 + len;
  }
  const bpp = colorType === 6 ? 4 : 3, stride = width * bpp;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const px = Buffer.alloc(width * height * 4);
  const prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    raw.copy(cur, 0, y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? cur[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let v = cur[i];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[i] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) px[4 * (y * width + x) + k] = cur[x * bpp + k];
      px[4 * (y * width + x) + 3] = bpp === 4 ? cur[x * bpp + 3] : 255;
    }
    cur.copy(prev);
  }
  return { width, height, px };
}
function hsv(r, g, b) {
  const mx = Math.max(r, g, b), mn = Math.min(r, g, b), d = mx - mn;
  let h = 0;
  if (d > 0) {
    if (mx === r) h = ((g - b) / d) % 6; else if (mx === g) h = (b - r) / d + 2; else h = (r - g) / d + 4;
    h *= 60;
    if (h < 0) h += 360;
  }
  return { h, s: mx > 0 ? d / mx : 0, v: mx / 255 };
}
function hueOf(hex) { const n = parseInt(hex.slice(1, 7), 16); return hsv((n >> 16) & 255, (n >> 8) & 255, n & 255).h; }
function isColour(img, x, y, hue) {
  const i = 4 * (y * img.width + x);
  const c = hsv(img.px[i], img.px[i + 1], img.px[i + 2]);
  const dh = Math.min(Math.abs(c.h - hue), 360 - Math.abs(c.h - hue));
  return c.s > 0.35 && c.v > 0.15 && dh < 13;
}
function countIn(img, box, pred) {
  let n = 0;
  if (!box) return 0;
  for (let y = box.y0; y <= box.y1; y++) for (let x = box.x0; x <= box.x1; x++) if (pred(x, y)) n++;
  return n;
}
const inside = (box, x, y) => box && x >= box.x0 && x <= box.x1 && y >= box.y0 && y <= box.y1;
function grow(box, m, w, h) {
  return box && { x0: Math.max(0, box.x0 - m), y0: Math.max(0, box.y0 - m), x1: Math.min(w - 1, box.x1 + m), y1: Math.min(h - 1, box.y1 + m) };
}
function union(a, b) {
  if (!a) return b;
  if (!b) return a;
  return { x0: Math.min(a.x0, b.x0), y0: Math.min(a.y0, b.y0), x1: Math.max(a.x1, b.x1), y1: Math.max(a.y1, b.y1) };
}

// ---- projection: the page's camera, computed here -------------------------------
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => { const n = Math.hypot(a[0], a[1], a[2]); return [a[0] / n, a[1] / n, a[2] / n]; };
function projector(cam, width, height) {
  const zAxis = unit(sub(cam.position, cam.target)), xAxis = unit(cross(cam.up, zAxis)), yAxis = cross(zAxis, xAxis);
  const f = 1 / Math.tan((cam.fov_deg * Math.PI) / 360), aspect = width / height;
  return (p) => {
    const d = sub(p, cam.position);
    const xc = dot(d, xAxis), yc = dot(d, yAxis), zc = dot(d, zAxis);
    if (zc >= 0) return null;
    return [((f / aspect) * xc / -zc + 1) / 2 * width, (1 - (f * yc) / -zc) / 2 * height];
  };
}
function rotate(q, v) {  // q = [x, y, z, w]
  const u = [q[0], q[1], q[2]], w = q[3];
  const t = cross(u, v).map((c) => 2 * c);
  const c2 = cross(u, t);
  return [v[0] + w * t[0] + c2[0], v[1] + w * t[1] + c2[1], v[2] + w * t[2] + c2[2]];
}
function localPoints(shape) {
  let h;
  if (shape.type === 'convex') return shape.vertices;
  if (shape.type === 'sphere') h = [shape.radius, shape.radius, shape.radius];
  else if (shape.type === 'capsule') h = [shape.radius, shape.radius, shape.half_length + shape.radius];
  else if (shape.type === 'cylinder') h = [shape.radius, shape.radius, shape.half_length];
  else h = shape.half_extents;
  const pts = [];
  for (let k = 0; k < 8; k++) pts.push([k & 1 ? h[0] : -h[0], k & 2 ? h[1] : -h[1], k & 4 ? h[2] : -h[2]]);
  return pts;
}
function projectedBox(project, shape, pose, k, width, height) {
  let box = null;
  for (const v of localPoints(shape)) {
    const r = rotate(pose.slice(k + 3, k + 7), v);
    const p = project([r[0] + pose[k], r[1] + pose[k + 1], r[2] + pose[k + 2]]);
    if (!p) continue;
    box = union(box, { x0: Math.floor(p[0]), y0: Math.floor(p[1]), x1: Math.ceil(p[0]), y1: Math.ceil(p[1]) });
  }
  if (!box) return null;
  const c = { x0: Math.max(0, box.x0), y0: Math.max(0, box.y0), x1: Math.min(width - 1, box.x1), y1: Math.min(height - 1, box.y1) };
  return c.x0 <= c.x1 && c.y0 <= c.y1 ? c : null;
}

// ---- the browser -----------------------------------------------------------------
const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const context = await browser.newContext({ viewport: { width: 1000, height: 720 }, deviceScaleFactor: 1 });

async function openPage(file) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) errors.push('request: ' + r.url()); });
  await page.goto(pathToFileURL(file).href);
  await page.waitForSelector('body[data-frame-ready]', { timeout: 30000 });
  // The checks below are on the collision shapes alone; the visual meshes' own check turns them on.
  await page.evaluate(() => { window.handplanView.setGhost(false); window.handplanView.setLayers({ visual: false }); window.handplanView.resetCamera(); });
  return { page, errors };
}
async function shot(page, t, name) {
  await page.evaluate((tt) => window.handplanView.setTime(tt), t);
  const file = path.join(out, name);
  const buf = await page.locator('#view').screenshot({ path: file });
  return decodePng(buf);
}

try {
  // The planned path: start and end.
  {
    const { page, errors } = await openPage(planPage);
    const data = await page.evaluate(() => window.handplanView.data);
    const duration = data.duration;
    check(data.frames.t.length > 2 && duration > 0, `the page has ${data.frames.t.length} frames over ${duration} s`);
    const start = await shot(page, 0, 'viewer-start.png');
    const end = await shot(page, duration, 'viewer-end.png');
    const { width, height } = start;
    const project = projector(data.camera, width, height);
    const robotHue = hueOf(data.colours.robot);
    const last = data.frames.poses.length - 1;
    const robotBox = (k) => data.robot.shapes.reduce((b, s, i) => union(b, projectedBox(project, s.shape, data.frames.poses[k], 7 * i, width, height)), null);
    const boxStart = robotBox(0), boxEnd = robotBox(last);
    for (const [img, box, when] of [[start, boxStart, 'start'], [end, boxEnd, 'end']]) {
      const robotPixels = countIn(img, box, (x, y) => isColour(img, x, y, robotHue));
      check(robotPixels > 300, `robot drawn at the ${when}: ${robotPixels} robot-coloured pixels inside its projected box`);
      const outside = countIn(img, { x0: 0, y0: 0, x1: width - 1, y1: height - 1 },
                              (x, y) => !inside(grow(box, 3, width, height), x, y) && isColour(img, x, y, robotHue));
      check(outside <= 0.01 * robotPixels, `robot at the ${when} nowhere else: ${outside} robot-coloured pixels outside its box`);
      data.obstacles.forEach((o, i) => {
        const ob = projectedBox(project, o.shape, o.pose, 0, width, height);
        const n = countIn(img, ob, (x, y) => isColour(img, x, y, hueOf(o.colour)));
        check(n > 30, `obstacle ${o.name} drawn at the ${when}: ${n} pixels of its colour inside its projected box`);
        const stray = countIn(img, { x0: 0, y0: 0, x1: width - 1, y1: height - 1 },
                              (x, y) => !inside(grow(ob, 3, width, height), x, y) && isColour(img, x, y, hueOf(o.colour)));
        check(stray <= 0.01 * Math.max(n, 1) || data.obstacles.some((p, j) => j !== i && p.colour === o.colour),
              `obstacle ${o.name} at the ${when} nowhere else: ${stray} pixels of its colour outside its box`);
      });
    }
    const moved = union(boxStart, boxEnd);
    const differs = (x, y) => { const i = 4 * (y * width + x); return Math.abs(start.px[i] - end.px[i]) + Math.abs(start.px[i + 1] - end.px[i + 1]) + Math.abs(start.px[i + 2] - end.px[i + 2]) > 30; };
    const changed = countIn(start, moved, differs);
    const all = { x0: 0, y0: 0, x1: width - 1, y1: height - 1 };
    const elsewhere = countIn(start, all, (x, y) => !inside(grow(boxStart, 3, width, height), x, y) && !inside(grow(boxEnd, 3, width, height), x, y) && differs(x, y));
    check(changed > 500, `start and end frames differ where the robot moved: ${changed} pixels`);
    check(elsewhere === 0, `and nowhere else: ${elsewhere} pixels`);
    // The visual meshes, where the robot file names ones that exist (the SAH's are in ../shared).
    if (data.visual.available) {
      await page.evaluate(() => window.handplanView.setLayers({ visual: true }));
      const withMeshes = await shot(page, 0, 'viewer-start-meshes.png');
      await page.evaluate(() => window.handplanView.setLayers({ visual: false }));
      const px = (img, x, y) => 4 * (y * img.width + x);
      const meshDiff = (x, y) => { const i = px(start, x, y); return Math.abs(start.px[i] - withMeshes.px[i]) + Math.abs(start.px[i + 1] - withMeshes.px[i + 1]) + Math.abs(start.px[i + 2] - withMeshes.px[i + 2]) > 30; };
      const hand = data.robot.shapes.reduce((b, sh, i) => (sh.hand ? union(b, projectedBox(project, sh.shape, data.frames.poses[0], 7 * i, width, height)) : b), null);
      const onHand = countIn(start, grow(hand, 8, width, height), meshDiff);
      const offHand = countIn(start, { x0: 0, y0: 0, x1: width - 1, y1: height - 1 }, (x, y) => !inside(grow(hand, 8, width, height), x, y) && meshDiff(x, y));
      check(onHand > 200 && offHand === 0, `the visual meshes (${data.visual.meshes.length} meshes, ${data.visual.instances.length} links) draw over the hand: ${onHand} pixels changed there, ${offHand} elsewhere`);
    } else {
      console.log(`note visual meshes not drawn: ${data.visual.reason}`);
    }
    const readout = await page.locator('#readout').textContent();
    check(/waypoint \d+ of \d+/.test(readout) && /t = /.test(readout), `the readout shows time and waypoint: "${readout}"`);
    const planner = await page.locator('#planner').textContent();
    check(planner.includes('pmd') && planner.includes('seed 1'), `the planner is shown: "${planner}"`);
    check(errors.length === 0, `no JavaScript error on the plan page${errors.length ? ': ' + errors.join(' | ') : ''}`);
    await page.close();
  }
  // The hostile name and the rejected path: text stays text, the first contact is red.
  {
    const { page, errors } = await openPage(hostilePage);
    const dom = await page.evaluate(() => ({
      images: document.querySelectorAll('img').length,
      pwned: window.X === 1,
      names: [...document.querySelectorAll('#obstacle-list li')].map((li) => li.textContent),
      validation: document.getElementById('validation').textContent,
    }));
    check(dom.images === 0 && !dom.pwned, `the hostile obstacle name made no element and ran nothing (${dom.images} img)`);
    check(dom.names.some((n) => n.startsWith(hostileName + ' (')), 'the hostile name is shown as text, exactly');
    check(dom.names.some((n) => n.startsWith(separatorName + ' (')), 'a name with U+2028 and U+2029 is shown exactly');
    check(dom.validation.startsWith('invalid: collision'), `the rejected path says so: "${dom.validation}"`);
    const data = await page.evaluate(() => window.handplanView.data);
    const c = data.validation.contact;
    check(c && c.kind === 'scene', `the first contact is with the scene: ${c && c.a_name} vs ${c && c.b_name}`);
    const img = await shot(page, data.validation.t, 'viewer-contact.png');
    const k = data.frames.t.findIndex((t) => Math.abs(t - data.validation.t) < 1e-9);
    const project = projector(data.camera, img.width, img.height);
    const redHue = hueOf(data.colours.contact);
    const shapeBox = projectedBox(project, data.robot.shapes[c.a].shape, data.frames.poses[k], 7 * c.a, img.width, img.height);
    const obstacleBox = projectedBox(project, data.obstacles[c.b].shape, data.obstacles[c.b].pose, 0, img.width, img.height);
    const redShape = countIn(img, shapeBox, (x, y) => isColour(img, x, y, redHue));
    const redObstacle = countIn(img, obstacleBox, (x, y) => isColour(img, x, y, redHue));
    check(k >= 0 && redShape > 5, `the colliding robot shape is red at the first contact: ${redShape} red pixels in its box`);
    check(redObstacle > 5, `the obstacle hit is red: ${redObstacle} red pixels in its box`);
    const after = await shot(page, data.duration, 'viewer-contact-end.png');
    const redAfter = countIn(after, { x0: 0, y0: 0, x1: after.width - 1, y1: after.height - 1 }, (x, y) => isColour(after, x, y, redHue));
    check(redAfter <= 0.02 * (redShape + redObstacle), `no red away from the contact: ${redAfter} red pixels at the end (edge blends)`);
    check(errors.length === 0, `no JavaScript error on the hostile page${errors.length ? ': ' + errors.join(' | ') : ''}`);
    await page.close();
  }
  // Without a result: the start (and the goal as a ghost), no animation.
  {
    const { page, errors } = await openPage(startGoalPage);
    const state = await page.evaluate(() => ({ duration: window.handplanView.duration, frames: window.handplanView.data.frames.t.length, planner: document.getElementById('planner').textContent }));
    check(state.duration === 0 && state.frames === 1 && state.planner.startsWith('no result'), `a page without a result shows start and goal (${state.frames} frame)`);
    check(errors.length === 0, `no JavaScript error on the start/goal page${errors.length ? ': ' + errors.join(' | ') : ''}`);
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(`${checks - failures} passed, ${failures} failed`);
console.log(`screenshots: ${path.join(out, 'viewer-start.png')} ${path.join(out, 'viewer-end.png')} ${path.join(out, 'viewer-contact.png')}`);
process.exit(failures === 0 ? 0 : 1);
