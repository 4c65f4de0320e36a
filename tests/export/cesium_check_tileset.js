#!/usr/bin/env node
// Headless check that CesiumJS loads and renders a 3D Tiles tileset (gprmap export --format
// 3dtiles): Debian's Chromium driven by playwright-core, WebGL in software (SwiftShader), CesiumJS
// served from npm's `cesium` build by a local HTTP server, nothing fetched from elsewhere.
//
// usage: node cesium_check_tileset.js TILESET_DIR NODE_MODULES_DIR [expected_points]
//
// NODE_MODULES_DIR must contain cesium/Build/Cesium and playwright-core
// (installed by tools/install_deps.sh into .cache/node). Prints ONE JSON line to stdout; progress and
// diagnostics go to stderr. Exit status: 0 ok, 1 check failed, 2 usage/setup error.
//
// Environment:
//   CHROMIUM     browser executable (default /usr/bin/chromium)
//   TIMEOUT_S    overall time limit in seconds (default 90)
//   SCREENSHOT   if set, save a PNG of the page there
//   VIEWPORT     WxH (default 800x600)
//   POINT_SIZE   if set, style the tileset with this point size in pixels (nicer
//                screenshots; default: Cesium's default rendering, 1 px points)
//   MAX_SSE      tileset maximumScreenSpaceError (Cesium default 16); a small value
//                makes Cesium refine to (and load) more leaves for the same view
//   VERBOSE=1    echo browser console and HTTP requests to stderr
//   CONSOLE_LOG  if set, write every browser console message there, untruncated
'use strict';
const fs = require('fs');
const path = require('path');
const http = require('http');

const T_START = Date.now();
const argv = process.argv.slice(2);
if (argv.length < 2) {
  process.stderr.write('usage: node check_tileset.js TILESET_DIR NODE_MODULES_DIR [expected_points]\n');
  process.exit(2);
}
const tilesetDir = path.resolve(argv[0]);
const nodeModules = path.resolve(argv[1]);
const expectedPoints = argv[2] !== undefined ? Number(argv[2]) : null;
const cesiumDir = path.join(nodeModules, 'cesium', 'Build', 'Cesium');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const timeoutMs = Number(process.env.TIMEOUT_S || 90) * 1000;
// A hard stop past the deadline, should the browser or a page call hang.
setTimeout(() => {
  process.stderr.write(`check_tileset: no result ${timeoutMs / 1000 + 30} s after the start\n`);
  process.exit(1);
}, timeoutMs + 30000).unref();
const verbose = process.env.VERBOSE === '1';
const [vw, vh] = (process.env.VIEWPORT || '800x600').split('x').map(Number);

// WebGL without a GPU: ANGLE on SwiftShader's Vulkan (Chromium 156 falls back to it by itself;
// the flags keep it so should a later Chromium stop doing that).
const CHROMIUM_ARGS = ['--no-sandbox', '--disable-dev-shm-usage', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-default-apps', '--disable-extensions', '--mute-audio',
  '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'];

const MAX_MSG = 1200;
function clip(t) { return t.length > MAX_MSG ? t.slice(0, MAX_MSG) + ` ...[${t.length - MAX_MSG} more chars; see CONSOLE_LOG]` : t; }
const consoleLog = process.env.CONSOLE_LOG ? fs.createWriteStream(process.env.CONSOLE_LOG) : null;
function log(msg) { process.stderr.write(`[check_tileset ${((Date.now() - T_START) / 1000).toFixed(1)}s] ${msg}\n`); }

function fail(code, msg) {
  process.stderr.write(`check_tileset: ${msg}\n`);
  process.exit(code);
}
if (!fs.existsSync(path.join(tilesetDir, 'tileset.json'))) fail(2, `no tileset.json in ${tilesetDir}`);
if (!fs.existsSync(path.join(cesiumDir, 'Cesium.js'))) fail(2, `no Cesium build at ${cesiumDir}`);
if (!fs.existsSync(chromiumPath)) fail(2, `no browser at ${chromiumPath} (set CHROMIUM)`);
let chromium;
try {
  ({ chromium } = require(path.join(nodeModules, 'playwright-core')));
} catch (e) {
  fail(2, `cannot load playwright-core from ${nodeModules}: ${e.message}`);
}

// ---------------------------------------------------------------- page
const PAGE = `<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>tileset check</title>
<script>window.CESIUM_BASE_URL = '/cesium/';</script>
<script src="/cesium/Cesium.js"></script>
<link rel="stylesheet" href="/cesium/Widgets/widgets.css">
<style>html,body,#c{margin:0;padding:0;width:100%;height:100%;overflow:hidden;background:#000}</style>
</head><body><div id="c"></div>
<script src="/harness.js"></script>
</body></html>`;

// Runs in the browser. Reports through window.__harness.
const HARNESS_CFG = { pointSize: process.env.POINT_SIZE ? Number(process.env.POINT_SIZE) : 0,
  maxSse: process.env.MAX_SSE !== undefined && process.env.MAX_SSE !== '' ? Number(process.env.MAX_SSE) : null };
const HARNESS = `'use strict';
(function () {
  const CFG = ${JSON.stringify(HARNESS_CFG)};
  const H = window.__harness = { done: false, result: null, stage: 'start', tileFailed: [], tilesLoadedEvents: 0, tileLoads: 0 };
  function numbers(obj) {
    const out = {};
    for (const k of Object.keys(obj)) {
      const v = obj[k];
      if (typeof v === 'number' || typeof v === 'boolean') out[k.replace(/^_/, '')] = v;
    }
    return out;
  }
  function frames(viewer, n) {
    return new Promise((resolve) => {
      let i = 0;
      const remove = viewer.scene.postRender.addEventListener(() => { if (++i >= n) { remove(); resolve(); } });
    });
  }
  function grab(viewer) {
    const c = viewer.scene.canvas;
    const cv = document.createElement('canvas');
    cv.width = c.width; cv.height = c.height;
    const ctx = cv.getContext('2d', { willReadFrequently: true });
    ctx.drawImage(c, 0, 0);
    return ctx.getImageData(0, 0, cv.width, cv.height).data;
  }
  function partial(r) {
    // Whatever can still be read after a failure
    try {
      const ts = window.tileset;
      if (ts) {
        r.statistics = r.statistics || numbers(ts.statistics);
        const bs = ts.boundingSphere, cg = Cesium.Cartographic.fromCartesian(bs.center);
        if (cg) r.boundingSphere = r.boundingSphere || { lon: Cesium.Math.toDegrees(cg.longitude),
          lat: Cesium.Math.toDegrees(cg.latitude), height: cg.height, radius: bs.radius };
      }
    } catch (e) { /* ignore */ }
    return r;
  }
  const r = H.partial = { cesiumVersion: Cesium.VERSION };
  H.collectPartial = () => partial(r);
  async function main() {
    H.stage = 'viewer';
    const viewer = new Cesium.Viewer('c', {
      baseLayer: false, baseLayerPicker: false, geocoder: false, homeButton: false,
      sceneModePicker: false, navigationHelpButton: false, animation: false, timeline: false,
      fullscreenButton: false, infoBox: false, selectionIndicator: false, vrButton: false,
      projectionPicker: false, skyBox: false,
      terrainProvider: new Cesium.EllipsoidTerrainProvider(),
      requestRenderMode: false,
      contextOptions: { webgl: { preserveDrawingBuffer: true } },
    });
    window.viewer = viewer;
    viewer.scene.renderError.addEventListener((scene, err) => {
      H.renderError = String(err && err.message || err);
    });
    const ctx = viewer.scene.context;
    const gl = ctx._gl;
    const dbg = gl.getExtension('WEBGL_debug_renderer_info');
    r.webgl = { webgl2: !!ctx.webgl2, renderer: dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER),
      vendor: dbg ? gl.getParameter(dbg.UNMASKED_VENDOR_WEBGL) : gl.getParameter(gl.VENDOR) };
    H.stage = 'fromUrl';
    const tsOptions = {};
    if (CFG.maxSse !== null) {
      // Refine everything in view: no lower detail far off or at the screen's edges.
      tsOptions.maximumScreenSpaceError = CFG.maxSse;
      tsOptions.dynamicScreenSpaceError = false;
      tsOptions.foveatedScreenSpaceError = false;
    }
    const tileset = await Cesium.Cesium3DTileset.fromUrl('/tileset/tileset.json', tsOptions);
    window.tileset = tileset;
    tileset.tileFailed.addEventListener((e) => { H.tileFailed.push({ url: e.url, message: String(e.message) }); });
    tileset.tileLoad.addEventListener(() => { H.tileLoads++; });
    tileset.allTilesLoaded.addEventListener(() => { H.tilesLoadedEvents++; });
    if (CFG.pointSize) tileset.style = new Cesium.Cesium3DTileStyle({ pointSize: CFG.pointSize });
    viewer.scene.primitives.add(tileset);
    H.stage = 'zoomTo';
    // Straight down from far enough that the whole bounding sphere is in view (60 degrees of
    // field of view: 2.5 radii leave a margin), so that no leaf is culled by the frustum.
    await viewer.zoomTo(tileset, new Cesium.HeadingPitchRange(0, -Cesium.Math.PI_OVER_TWO,
      2.5 * tileset.boundingSphere.radius));
    H.stage = 'loading';
    // Wait until the tileset reports everything needed for this view as loaded,
    // stable for several frames.
    let snapshot = null;
    await new Promise((resolve, reject) => {
      let stable = 0;
      const watchdog = setInterval(() => {
        if (H.renderError) { clearInterval(watchdog); remove(); reject(new Error('Cesium render error: ' + H.renderError)); }
      }, 200);
      const remove = viewer.scene.postRender.addEventListener(() => {
        const s = tileset.statistics;
        H.progress = { pending: s.numberOfPendingRequests, processing: s.numberOfTilesProcessing,
          contentReady: s.numberOfTilesWithContentReady, points: s.numberOfPointsLoaded };
        if (tileset.tilesLoaded && s.numberOfPendingRequests === 0 && s.numberOfTilesProcessing === 0) stable++;
        else stable = 0;
        if (stable >= 10) { snapshot = numbers(s); clearInterval(watchdog); remove(); resolve(); }
      });
    });
    r.statistics = snapshot;
    H.stage = 'pixels';
    // Rendered-pixel check: difference between a frame with and without the tileset.
    viewer.useDefaultRenderLoop = false;
    viewer.render();
    const withTs = grab(viewer);
    tileset.show = false;
    viewer.render();
    const without = grab(viewer);
    tileset.show = true;
    viewer.render();
    let changed = 0;
    for (let i = 0; i < withTs.length; i += 4) {
      const d = Math.abs(withTs[i] - without[i]) + Math.abs(withTs[i + 1] - without[i + 1]) + Math.abs(withTs[i + 2] - without[i + 2]);
      if (d > 24) changed++;
    }
    r.pixelsFromTileset = changed;
    r.canvas = [viewer.scene.canvas.width, viewer.scene.canvas.height];
    viewer.useDefaultRenderLoop = true;
    // Tiles
    const tiles = { total: 0, withContent: 0, contentReady: 0, pointsInReadyContent: 0, maxDepth: 0 };
    (function walk(t, depth) {
      tiles.total++;
      tiles.maxDepth = Math.max(tiles.maxDepth, depth);
      if (t.hasRenderableContent) tiles.withContent++;
      if (t.hasRenderableContent && t.contentReady && t.content && typeof t.content.pointsLength === 'number') {
        tiles.contentReady++;
        tiles.pointsInReadyContent += t.content.pointsLength;
      }
      for (const c of t.children) walk(c, depth + 1);
    })(tileset.root, 0);
    r.tiles = tiles;
    const bs = tileset.boundingSphere;
    const cg = Cesium.Cartographic.fromCartesian(bs.center);
    r.boundingSphere = cg ? { lon: Cesium.Math.toDegrees(cg.longitude), lat: Cesium.Math.toDegrees(cg.latitude),
      height: cg.height, radius: bs.radius } : { center: [bs.center.x, bs.center.y, bs.center.z], radius: bs.radius };
    const cam = viewer.camera.positionCartographic;
    r.camera = { lon: Cesium.Math.toDegrees(cam.longitude), lat: Cesium.Math.toDegrees(cam.latitude), height: cam.height };
    r.tilesLoaded = tileset.tilesLoaded;
    r.allTilesLoadedEvents = H.tilesLoadedEvents;
    r.tileLoadEvents = H.tileLoads;
    H.stage = 'done';
    return r;
  }
  main().then((r) => { H.result = r; H.done = true; },
    (e) => { H.error = String(e && e.message || e); partial(r); H.done = true; });
})();
`;

// ---------------------------------------------------------------- server
const MIME = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.css': 'text/css',
  '.json': 'application/json', '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream', '.wasm': 'application/wasm', '.png': 'image/png',
  '.jpg': 'image/jpeg', '.svg': 'image/svg+xml', '.ktx2': 'image/ktx2', '.b3dm': 'application/octet-stream',
  '.pnts': 'application/octet-stream', '.subtree': 'application/octet-stream', '.xml': 'text/xml',
};
const http404 = [];
const served = { tileset: 0, tilesetBytes: 0, cesium: 0 };

function serveFile(res, root, rel, kind) {
  const file = path.resolve(root, '.' + path.posix.normalize('/' + rel));
  if (!file.startsWith(root + path.sep) && file !== root) { res.writeHead(403); res.end(); return false; }
  fs.stat(file, (err, st) => {
    if (err || !st.isFile()) {
      http404.push(`/${kind}/${rel}`);
      res.writeHead(404); res.end('not found');
      return;
    }
    res.writeHead(200, { 'Content-Type': MIME[path.extname(file).toLowerCase()] || 'application/octet-stream',
      'Content-Length': st.size, 'Cache-Control': 'no-store' });
    served[kind]++;
    if (kind === 'tileset') served.tilesetBytes += st.size;
    fs.createReadStream(file).pipe(res);
  });
  return true;
}

const server = http.createServer((req, res) => {
  let p;
  try { p = decodeURIComponent(new URL(req.url, 'http://x').pathname); } catch (e) { res.writeHead(400); res.end(); return; }
  if (verbose) log(`HTTP ${req.method} ${p}`);
  if (p === '/' || p === '/index.html') { res.writeHead(200, { 'Content-Type': MIME['.html'] }); res.end(PAGE); return; }
  if (p === '/harness.js') { res.writeHead(200, { 'Content-Type': MIME['.js'] }); res.end(HARNESS); return; }
  if (p === '/favicon.ico') { res.writeHead(204); res.end(); return; }
  if (p.startsWith('/cesium/')) { serveFile(res, cesiumDir, p.slice(8), 'cesium'); return; }
  if (p.startsWith('/tileset/')) { serveFile(res, tilesetDir, p.slice(9), 'tileset'); return; }
  http404.push(p);
  res.writeHead(404); res.end('not found');
});

// ---------------------------------------------------------------- main
async function main() {
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const origin = `http://127.0.0.1:${server.address().port}`;
  log(`serving ${tilesetDir} and ${cesiumDir} at ${origin}`);

  const out = { loaded: false, errors: [], warnings: [], tileset: tilesetDir, expectedPoints,
    settings: { viewport: [vw, vh], timeoutS: timeoutMs / 1000, ...HARNESS_CFG } };
  let browser = null, page = null, timedOut = false;
  const timer = setTimeout(() => { timedOut = true; }, timeoutMs);
  const deadline = () => Math.max(1000, timeoutMs - (Date.now() - T_START));

  try {
    const tLaunch = Date.now();
    browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: CHROMIUM_ARGS,
      timeout: deadline(), chromiumSandbox: false });
    out.browserVersion = browser.version();
    out.chromiumFlags = CHROMIUM_ARGS;
    log(`browser ${out.browserVersion} started in ${Date.now() - tLaunch} ms`);
    const context = await browser.newContext({ viewport: { width: vw, height: vh } });
    page = await context.newPage();
    // Nothing may leave this machine: block and record any non-local request.
    await page.route('**/*', (route) => {
      const u = route.request().url();
      if (u.startsWith(origin + '/') || u.startsWith('data:') || u.startsWith('blob:')) return route.continue();
      out.errors.push(`external request blocked: ${u}`);
      return route.abort();
    });
    page.on('console', (m) => {
      const text = m.text();
      if (verbose) log(`console.${m.type()}: ${clip(text)}`);
      if (consoleLog) consoleLog.write(`--- console.${m.type()}\n${text}\n`);
      if (m.type() === 'error') out.errors.push(`console.error: ${clip(text)}`);
      else if (m.type() === 'warning') out.warnings.push(clip(text));
    });
    page.on('pageerror', (e) => out.errors.push(`pageerror: ${e.stack || e.message || e}`));
    page.on('requestfailed', (r) => {
      const f = r.failure();
      if (!(f && /ERR_ABORTED|ERR_FAILED/.test(f.errorText) && !r.url().startsWith(origin))) {
        out.errors.push(`request failed: ${r.url()} ${f ? f.errorText : ''}`);
      }
    });
    page.on('crash', () => out.errors.push('page crashed'));

    const tPage = Date.now();
    await page.goto(origin + '/index.html', { waitUntil: 'load', timeout: deadline() });
    // Poll the in-page harness until done or the deadline.
    let state = null, lastStage = '';
    while (!timedOut) {
      state = await page.evaluate(() => window.__harness && {
        done: window.__harness.done, stage: window.__harness.stage, error: window.__harness.error,
        progress: window.__harness.progress, tileFailed: window.__harness.tileFailed,
        renderError: window.__harness.renderError,
      });
      if (state && state.stage !== lastStage) { log(`stage ${state.stage}`); lastStage = state.stage; }
      if (state && state.done) break;
      if (state && state.renderError) {
        await new Promise((r) => setTimeout(r, 1000)); // let the harness settle
        const done = await page.evaluate(() => window.__harness.done);
        if (!done) { state.error = `Cesium render error at stage '${state.stage}': ${state.renderError}`; break; }
      }
      await new Promise((r) => setTimeout(r, 250));
    }
    out.pageSeconds = (Date.now() - tPage) / 1000;
    if (state && state.tileFailed) for (const f of state.tileFailed) out.errors.push(`tileFailed: ${f.url}: ${f.message}`);
    if (timedOut) {
      out.errors.push(`timeout after ${timeoutMs / 1000} s at stage '${state && state.stage}' progress=${JSON.stringify(state && state.progress)}`);
    } else if (state.error) {
      out.errors.push(`harness: ${state.error}`);
    }
    if (timedOut || state.error) {
      // Partial results (statistics etc.) for diagnosis; `loaded` stays false.
      const part = await page.evaluate(() => window.__harness.collectPartial()).catch(() => null);
      if (part) Object.assign(out, part);
    } else {
      const r = await page.evaluate(() => window.__harness.result);
      Object.assign(out, r);
      out.loaded = true;
    }
    if (process.env.SCREENSHOT) {
      try {
        await page.screenshot({ path: process.env.SCREENSHOT, timeout: 20000 });
        out.screenshot = path.resolve(process.env.SCREENSHOT);
      } catch (e) { out.errors.push(`screenshot failed: ${e.message}`); }
    }
  } catch (e) {
    out.errors.push(`${timedOut ? 'timeout: ' : ''}${e.message.split('\n')[0]}`);
  } finally {
    clearTimeout(timer);
    if (browser) await browser.close().catch(() => {});
    if (consoleLog) consoleLog.end();
    server.close();
  }

  for (const p of http404) out.errors.push(`HTTP 404: ${p}`);
  out.served = served;
  // Verdict
  const st = out.statistics || {};
  const pointsLoaded = st.numberOfPointsLoaded || 0;
  if (out.loaded && pointsLoaded === 0) out.errors.push('no points loaded (statistics.numberOfPointsLoaded == 0)');
  if (out.loaded && !(st.numberOfPointsSelected > 0)) out.errors.push('no points selected for rendering in the last frame');
  if (out.loaded && !(out.pixelsFromTileset > 0)) out.errors.push('tileset changed no pixels on the canvas');
  if (out.loaded && expectedPoints !== null && pointsLoaded !== expectedPoints) {
    out.errors.push(`points loaded ${pointsLoaded} != expected ${expectedPoints}`);
  }
  out.ok = out.loaded && out.errors.length === 0;
  out.seconds = (Date.now() - T_START) / 1000;
  process.stdout.write(JSON.stringify(out) + '\n');
  process.exitCode = out.ok ? 0 : 1;
}

main().catch((e) => { process.stderr.write(`check_tileset: ${e.stack || e}\n`); process.exit(2); });
