// Reads a LAS file with vis.gl's loaders.gl (npm @loaders.gl/las, its laz-rs decoder, which reads
// LAS 1.4 point formats 0-10) and prints what the tests compare, as one JSON object: version,
// point format, point count, bounds, a histogram of classifications.
// Usage: node read_las.mjs NODE_MODULES FILE.las
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';

const [nodeModules, file] = process.argv.slice(2);
const dist = path.join(nodeModules, '@loaders.gl', 'las', 'dist');
const url = (p) => pathToFileURL(path.join(dist, p)).href;

try {
  // The loader's own parse fetches its WebAssembly by URL, which Node cannot; it is given here.
  const { default: initLazRs } = await import(url('libs/laz-rs-wasm/laz_rs_wasm.js'));
  await initLazRs({ module_or_path: fs.readFileSync(path.join(dist, 'libs/laz-rs-wasm/laz_rs_wasm_bg.wasm')) });
  const { parseLAS } = await import(url('lib/laz-rs-wasm/parse-las.js'));
  const data = fs.readFileSync(file);
  const buffer = data.buffer.slice(data.byteOffset, data.byteOffset + data.length);
  const mesh = parseLAS(buffer, { las: { shape: 'mesh', fp64: true, skip: 1, colorDepth: 8 } });
  const header = mesh.loaderData;
  const positions = mesh.attributes.POSITION.value;
  const classes = {};
  for (const c of mesh.attributes.classification.value) classes[c] = (classes[c] || 0) + 1;
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let a = 0; a < 3; ++a) {
      min[a] = Math.min(min[a], positions[i + a]);
      max[a] = Math.max(max[a], positions[i + a]);
    }
  }
  console.log(JSON.stringify({
    version: header.versionAsString, format: header.pointsFormatId, points: mesh.header.vertexCount,
    min, max, classes,
  }));
} catch (e) {
  console.error(`read_las: ${file}: ${e.message || e}`);
  process.exit(1);
}
