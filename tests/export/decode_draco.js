// Decodes gprmap's .drc point tiles with the reference JavaScript decoder (npm's draco3d) and
// prints, per file, what the tests compare: point count, class histogram, position bounds,
// confidence range and the geometry metadata. Usage: node decode_draco.js FILE.drc...
'use strict';
const fs = require('fs');
const draco3d = require('draco3d');

function attributeByName(m, decoder, pc, name) {
  const id = decoder.GetAttributeIdByMetadataEntry(pc, 'name', name);
  if (id < 0) throw new Error(`no attribute named ${name}`);
  return decoder.GetAttribute(pc, id);
}

function floats(m, decoder, pc, attr) {
  const a = new m.DracoFloat32Array();
  decoder.GetAttributeFloatForAllPoints(pc, attr, a);
  const out = new Float64Array(a.size());
  for (let i = 0; i < a.size(); ++i) out[i] = a.GetValue(i);
  m.destroy(a);
  return out;
}

draco3d.createDecoderModule({}).then((m) => {
  const results = [];
  for (const file of process.argv.slice(2)) {
    const data = fs.readFileSync(file);
    const buffer = new m.DecoderBuffer();
    buffer.Init(new Int8Array(data.buffer, data.byteOffset, data.length), data.length);
    const decoder = new m.Decoder();
    if (decoder.GetEncodedGeometryType(buffer) !== m.POINT_CLOUD) throw new Error(`${file}: not a point cloud`);
    const pc = new m.PointCloud();
    const status = decoder.DecodeBufferToPointCloud(buffer, pc);
    if (!status.ok()) throw new Error(`${file}: ${status.error_msg()}`);
    const n = pc.num_points();
    const pos = floats(m, decoder, pc, decoder.GetAttribute(pc, decoder.GetAttributeId(pc, m.POSITION)));
    const cls = new m.DracoUInt8Array();
    decoder.GetAttributeUInt8ForAllPoints(pc, attributeByName(m, decoder, pc, 'class'), cls);
    const classes = {};
    for (let i = 0; i < n; ++i) classes[cls.GetValue(i)] = (classes[cls.GetValue(i)] || 0) + 1;
    const conf = floats(m, decoder, pc, attributeByName(m, decoder, pc, 'confidence'));
    const depth = floats(m, decoder, pc, attributeByName(m, decoder, pc, 'depth_m'));
    const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < n; ++i) for (let k = 0; k < 3; ++k) {
      min[k] = Math.min(min[k], pos[3 * i + k]);
      max[k] = Math.max(max[k], pos[3 * i + k]);
    }
    const querier = new m.MetadataQuerier();
    const meta = decoder.GetMetadata(pc);
    results.push({
      file, points: n, classes, min, max,
      confidence: [Math.min(...conf), Math.max(...conf)],
      depth_m: [Math.min(...depth), Math.max(...depth)],
      crs: querier.GetStringEntry(meta, 'crs'),
      tile_key: querier.GetStringEntry(meta, 'tile_key'),
    });
  }
  process.stdout.write(JSON.stringify(results) + '\n');
}).catch((e) => { process.stderr.write(`decode_draco: ${e.message}\n`); process.exit(1); });
