// Reads a LAS file with vis.gl's loaders.gl (npm @loaders.gl/las, the parser of its laz-rs
// variant, which reads LAS 1.4 point formats 0-10; an uncompressed file needs no WebAssembly) and
// prints what the tests compare, as one JSON object: version, point format, the header's count and
// the points decoded, bounds, a histogram of classifications.
// Usage: node read_las.mjs NODE_MODULES FILE.las
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';

const [nodeModules, file] = process.argv.slice(2);
const dist = path.join(nodeModules, '@loaders.gl', 'las', 'dist');
const url = (p) => pathToFileURL(path.join(dist, p)).href;

try {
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
    version: header.versionAsString, format: header.pointsFormatId, points: header.pointsCount,
    decoded: positions.length / 3,
    min, max, classes,
  }));
} catch (e) {
  console.error(`read_las: ${file}: ${e.message || e}`);
  process.exit(1);
}
