// An independent reader of TEXMESH_adaptive_streaming, written from spec/README.md alone (not from the C++):
// the glTF container, buffers and buffer views, the binary tables byte for byte (little-endian; sizes
// uint32[qualities][tiles], usedTiles uint8[tiles], featureCounts uint32[tiles], gamma.totalSizes
// uint64[count], gamma.qualities uint8[count][tiles]; rateDistortion.distortions float32[qualities][tiles],
// fallbackDistortions float32[tiles], lambda.values float64[count], lambda.totalSizes uint64[count],
// lambda.qualities uint8[count][tiles]; progressive.tileStrips uint8[tiles], scanSizes uint32[tiles][scans],
// steps uint16[stepCount][2], stepDistortions float32[stepCount]), each level's index data, and the
// progressive stream file's tiles.
import fs from 'node:fs';
import path from 'node:path';

export const EXTENSION = 'TEXMESH_adaptive_streaming';

// The JSON of a .gltf or .glb and the .glb binary chunk (null for a .gltf).
export function parseContainer(bytes) {
  const magic = new TextDecoder().decode(bytes.subarray(0, 4));
  if (magic !== 'glTF') return { json: JSON.parse(new TextDecoder().decode(bytes)), bin: null };
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
  let bin = null;
  const at = 20 + jsonLength;
  if (at + 8 <= bytes.length && view.getUint32(at + 4, true) === 0x004e4942) bin = bytes.subarray(at + 8, at + 8 + view.getUint32(at, true));
  return { json, bin };
}

export function readBundle(file) {
  const { json, bin } = parseContainer(new Uint8Array(fs.readFileSync(file)));
  const dir = path.dirname(file);
  const buffers = (json.buffers ?? []).map((b, i) => {
    if (b.uri === undefined) return i === 0 ? bin : null;
    if (b.uri.startsWith('data:')) return new Uint8Array(Buffer.from(b.uri.slice(b.uri.indexOf(',') + 1), 'base64'));
    return new Uint8Array(fs.readFileSync(path.join(dir, decodeURIComponent(b.uri))));
  });
  const viewBytes = (index) => {
    const v = json.bufferViews[index];
    return buffers[v.buffer].subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength);
  };
  const ext = json.extensions?.[EXTENSION];
  if (!ext) throw new Error(`${file}: no ${EXTENSION} extension`);
  return { file, json, ext, buffers, viewBytes };
}

const le = (bytes) => new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);

export function uint16Table(bytes, count) {
  if (bytes.length !== count * 2) throw new Error(`table of ${bytes.length} bytes, the layout needs ${count * 2}`);
  const d = le(bytes);
  return Array.from({ length: count }, (_, i) => d.getUint16(i * 2, true));
}

export function uint32Table(bytes, count) {
  if (bytes.length !== count * 4) throw new Error(`table of ${bytes.length} bytes, the layout needs ${count * 4}`);
  const d = le(bytes);
  return Array.from({ length: count }, (_, i) => d.getUint32(i * 4, true));
}

export function uint64Table(bytes, count) {
  if (bytes.length !== count * 8) throw new Error(`table of ${bytes.length} bytes, the layout needs ${count * 8}`);
  const d = le(bytes);
  return Array.from({ length: count }, (_, i) => Number(d.getBigUint64(i * 8, true)));
}

export function float32Table(bytes, count) {
  if (bytes.length !== count * 4) throw new Error(`table of ${bytes.length} bytes, the layout needs ${count * 4}`);
  const d = le(bytes);
  return Array.from({ length: count }, (_, i) => d.getFloat32(i * 4, true));
}

export function float64Table(bytes, count) {
  if (bytes.length !== count * 8) throw new Error(`table of ${bytes.length} bytes, the layout needs ${count * 8}`);
  const d = le(bytes);
  return Array.from({ length: count }, (_, i) => d.getFloat64(i * 8, true));
}

// The choice "keep the fallback" in rateDistortion.lambda.qualities.
export const KEEP_FALLBACK = 255;

export function uint8Table(bytes, count) {
  if (bytes.length !== count) throw new Error(`table of ${bytes.length} bytes, the layout needs ${count}`);
  return Array.from(bytes);
}

// The tables of one tiled texture, by the spec's layouts.
export function readTables(bundle, texture) {
  const tiles = texture.columns * texture.rows;
  const sizes = uint32Table(bundle.viewBytes(texture.sizes), texture.qualities.length * tiles);
  const used = uint8Table(bundle.viewBytes(texture.usedTiles), tiles);
  const scales = texture.scales.map((s) => ({
    featureCounts: uint32Table(bundle.viewBytes(s.featureCounts), tiles),
    totalSizes: uint64Table(bundle.viewBytes(s.gamma.totalSizes), s.gamma.count),
    qualities: uint8Table(bundle.viewBytes(s.gamma.qualities), s.gamma.count * tiles),
  }));
  let rd = null;
  if (texture.rateDistortion) {
    const r = texture.rateDistortion;
    rd = {
      distortions: float32Table(bundle.viewBytes(r.distortions), texture.qualities.length * tiles),
      fallback: float32Table(bundle.viewBytes(r.fallbackDistortions), tiles),
      lambdas: float64Table(bundle.viewBytes(r.lambda.values), r.lambda.count),
      totalSizes: uint64Table(bundle.viewBytes(r.lambda.totalSizes), r.lambda.count),
      qualities: uint8Table(bundle.viewBytes(r.lambda.qualities), r.lambda.count * tiles),
    };
  }
  let progressive = null;
  if (texture.progressive) {
    const p = texture.progressive;
    progressive = {
      tileStrips: uint8Table(bundle.viewBytes(p.tileStrips), tiles),
      scanSizes: uint32Table(bundle.viewBytes(p.scanSizes), tiles * p.scans),
      steps: uint16Table(bundle.viewBytes(p.steps), p.stepCount * 2),
      stepDistortions: float32Table(bundle.viewBytes(p.stepDistortions), p.stepCount),
    };
  }
  return { tiles, size: (q, t) => sizes[q * tiles + t], used, scales, rd, progressive };
}

// The progressive stream read as the spec lays it out: every tile's JPEG after its last step (frame,
// then per scan the strip's markers and the tile's data, then EOI), and where the steps' data ended.
export function readStreamTiles(bundle, texture, tables) {
  const p = texture.progressive;
  const file = new Uint8Array(fs.readFileSync(path.join(path.dirname(bundle.file), decodeURIComponent(p.uri))));
  const { scanSizes, steps, tileStrips } = tables.progressive;
  const data = Array.from({ length: tables.tiles }, () => []);
  let at = p.headerLength;
  for (let i = 0; i < p.stepCount; i++) {
    const [t, n] = [steps[2 * i], steps[2 * i + 1]];
    for (let k = data[t].length; k < n; k++) {
      const size = scanSizes[t * p.scans + k];
      data[t].push(file.subarray(at, at + size));
      at += size;
    }
  }
  const slice = ([offset, length]) => file.subarray(offset, offset + length);
  const jpegs = data.map((scans, t) => {
    if (scans.length === 0) return null;
    const strip = p.strips[tileStrips[t]];
    const parts = [slice(strip.frame)];
    scans.forEach((d, k) => parts.push(slice(strip.scanMarkers[k]), d));
    parts.push(Uint8Array.of(0xff, 0xd9));
    return Buffer.concat(parts);
  });
  return { fileLength: file.length, end: at, jpegs };
}

// Triangle indices of an accessor (UNSIGNED_BYTE, SHORT or INT scalars, tightly packed or strided).
export function readIndices(bundle, accessorIndex) {
  const a = bundle.json.accessors[accessorIndex];
  const width = { 5121: 1, 5123: 2, 5125: 4 }[a.componentType];
  const stride = bundle.json.bufferViews[a.bufferView].byteStride ?? width;
  const d = le(bundle.viewBytes(a.bufferView));
  const get = { 1: (o) => d.getUint8(o), 2: (o) => d.getUint16(o, true), 4: (o) => d.getUint32(o, true) }[width];
  return Array.from({ length: a.count }, (_, i) => get((a.byteOffset ?? 0) + i * stride));
}
