// Checks that the independent reader (texmesh_reader.mjs) agrees with `texmesh-gltf inspect --json` on
// every bundle given, and recomputes from the raw tables what the spec defines (D_i(Gamma) from sizes and
// the Gamma qualities; each level's indices inside its prefix; triangle counts from the index data; each
// lambda row's choices by the equal-slope rule, its bytes and its weighted PSNR; the progressive stream's
// texture at inspect's cuts, and the stream file as its steps lay it out, every tile's JPEG a progressive
// one of the tile's size).
// Usage: node reader_agrees.mjs CLI BUNDLE...   Exit 1 on any disagreement.
import { execFileSync } from 'node:child_process';
import { KEEP_FALLBACK, readBundle, readIndices, readStreamTiles, readTables } from './texmesh_reader.mjs';

const [cli, ...files] = process.argv.slice(2);
if (!cli || files.length === 0) {
  console.error('usage: node reader_agrees.mjs CLI BUNDLE...');
  process.exit(2);
}
let failures = 0;
// A JPEG's frame type and size: the SOF marker's code and its height and width.
function frameOf(jpeg) {
  for (let at = 2; at + 9 < jpeg.length; ) {
    const marker = jpeg[at + 1], length = (jpeg[at + 2] << 8) | jpeg[at + 3];
    if (marker >= 0xc0 && marker <= 0xc2) return { marker, height: (jpeg[at + 5] << 8) | jpeg[at + 6], width: (jpeg[at + 7] << 8) | jpeg[at + 8] };
    at += 2 + length;
  }
  return null;
}

const check = (ok, what) => {
  if (!ok) {
    failures++;
    console.log(`FAIL ${what}`);
  }
};
const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a), Math.abs(b));

// Each row by the spec's rule: per used tile the choice of least E + lambda * bytes (the fallback costs no
// bytes; ties to the fallback, then the lower index), the row's bytes, and the weighted PSNR inspect shows.
// The stream cut where inspect cut it (the last whole step within each budget of the steps' data), its
// weighted PSNR from the tables; the file's layout; every tile a progressive JPEG of its rectangle.
function checkProgressive(file, i, bundle, texture, tables, stream) {
  const p = texture.progressive, { scanSizes, steps, stepDistortions } = tables.progressive;
  const psnr = (se) => (se > 0 ? 10 * Math.log10((255 * 255 * texture.rateDistortion.coveredTexels) / se) : 99);
  const now = tables.rd.fallback.map((e, t) => (tables.used[t] ? e : 0));
  const have = new Array(tables.tiles).fill(0);
  let se = now.reduce((a, b) => a + b, 0), bytes = 0, step = 0;
  for (const cut of stream.cuts) {
    for (; step < p.stepCount; step++) {
      const [t, n] = [steps[2 * step], steps[2 * step + 1]];
      let b = 0;
      for (let k = have[t]; k < n; k++) b += scanSizes[t * p.scans + k];
      if (bytes + b > cut.bytes) break;
      bytes += b;
      have[t] = n;
      se -= now[t] - stepDistortions[step];
      now[t] = stepDistortions[step];
    }
    check(Math.abs(psnr(se) - cut.psnr) < 1e-3, `${file}: texture ${i} stream cut at ${cut.bytes} bytes: ${psnr(se)} dB here, ${cut.psnr} in inspect`);
  }
  const { fileLength, end, jpegs } = readStreamTiles(bundle, texture, tables);
  check(fileLength === p.byteLength && end === p.byteLength, `${file}: texture ${i} stream of ${fileLength} bytes, byteLength ${p.byteLength}, steps end at ${end}`);
  jpegs.forEach((jpeg, t) => {
    if (!jpeg) return;
    const [x, y] = [t % texture.columns, Math.floor(t / texture.columns)];
    const w = Math.min(texture.tileWidth, texture.width - x * texture.tileWidth), h = Math.min(texture.tileHeight, texture.height - y * texture.tileHeight);
    const frame = frameOf(jpeg);
    check(frame && frame.marker === 0xc2 && frame.width === w && frame.height === h, `${file}: texture ${i} tile ${t} from the stream is a progressive ${w}x${h} JPEG`);
  });
}

function checkRateDistortion(file, i, texture, tables, row) {
  const { rd, tiles } = tables;
  const psnr = (se) => (se > 0 ? 10 * Math.log10((255 * 255 * texture.rateDistortion.coveredTexels) / se) : 99);
  check(row.rows.length === rd.lambdas.length, `${file}: texture ${i} lambda count`);
  for (let g = 0; g < rd.lambdas.length; g++) {
    const lambda = rd.lambdas[g];
    if (g > 0 && !(lambda > rd.lambdas[g - 1])) check(false, `${file}: texture ${i} slopes ascend at ${g}`);
    let bytes = 0, se = 0, kept = 0;
    for (let t = 0; t < tiles; t++) {
      if (!tables.used[t]) continue;
      let best = KEEP_FALLBACK, bestCost = rd.fallback[t];
      for (let k = 0; k < texture.qualities.length; k++) {
        const cost = rd.distortions[k * tiles + t] + lambda * tables.size(k, t);
        if (cost < bestCost) [best, bestCost] = [k, cost];
      }
      const chosen = rd.qualities[g * tiles + t];
      const chosenCost = chosen === KEEP_FALLBACK ? rd.fallback[t] : rd.distortions[chosen * tiles + t] + lambda * tables.size(chosen, t);
      if (chosenCost > bestCost + 1e-9 * Math.max(1, Math.abs(bestCost))) {
        check(false, `${file}: texture ${i} row ${g} tile ${t}: choice ${chosen} is not the equal-slope one (${best})`);
        return;
      }
      if (chosen === KEEP_FALLBACK) kept++, (se += rd.fallback[t]);
      else (bytes += tables.size(chosen, t)), (se += rd.distortions[chosen * tiles + t]);
    }
    const r = row.rows[g];
    check(bytes === rd.totalSizes[g] && r.bytes === bytes && r.keptFallback === kept && Math.abs(r.psnr - psnr(se)) < 1e-6 && near(r.lambda, lambda),
          `${file}: texture ${i} row ${g}: ${bytes} bytes, ${kept} kept, ${psnr(se).toFixed(3)} dB`);
  }
}

for (const file of files) {
  const inspected = JSON.parse(execFileSync(cli, ['inspect', file, '--json'], { encoding: 'utf8', maxBuffer: 64 << 20 })).streaming;
  const b = readBundle(file);
  const { ext, json } = b;
  const before = failures;
  check(inspected.fallbackLevel === ext.fallbackLevel, `${file}: fallbackLevel`);
  const finest = ext.levels.at(-1).vertexCount;
  const viewLength = (accessor) => json.bufferViews[json.accessors[accessor].bufferView].byteLength;
  ext.levels.forEach((l, k) => {
    const row = inspected.levels[k];
    const bytes = Object.values(l.vertices).reduce((s, a) => s + viewLength(a), 0) + l.primitives.reduce((s, p) => s + viewLength(p.indices), 0);
    check(row && row.vertices === l.vertexCount && row.triangles === l.triangleCount && row.scale === l.scale && near(row.sigma, l.sigma) &&
          row.featurePoints === l.featurePointCount && near(row.errorMax, l.geometricError.max) && near(row.errorRms, l.geometricError.rms) &&
          row.verticesRemoved === finest - l.vertexCount && row.bytes === bytes, `${file}: level ${k} record`);
    let triangles = 0;
    for (const p of l.primitives) {
      const indices = readIndices(b, p.indices);
      triangles += indices.length / 3;
      check(indices.every((i) => i < l.vertexCount), `${file}: level ${k} indices inside its prefix of ${l.vertexCount}`);
    }
    check(triangles === l.triangleCount, `${file}: level ${k} index data holds triangleCount triangles`);
  });
  check(inspected.levels.length === ext.levels.length, `${file}: level count`);
  (ext.textures ?? []).forEach((t, i) => {
    const row = inspected.textures[i];
    const tables = readTables(b, t);
    const used = tables.used.reduce((s, u) => s + u, 0);
    check(row.usedTiles === used && row.columns === t.columns && row.rows === t.rows && row.width === t.width && row.height === t.height &&
          JSON.stringify(row.qualities) === JSON.stringify(t.qualities), `${file}: texture ${i} grid and ladder`);
    t.qualities.forEach((q, k) => {
      let bytes = 0;
      for (let tile = 0; tile < tables.tiles; tile++) if (tables.used[tile]) bytes += tables.size(k, tile);
      check(row.bytesPerQuality[k] === bytes, `${file}: texture ${i} bytes at quality ${q}`);
    });
    t.scales.forEach((s, si) => {
      const st = tables.scales[si];
      const g = Math.round((s.meanEta - s.gamma.first) / s.gamma.step);
      check(row.scales[si].bytesAtMeanEta === st.totalSizes[g] && row.scales[si].defaultQuality === s.defaultQuality &&
            row.scales[si].featurePoints === s.featurePoints, `${file}: texture ${i} scale ${si} record`);
      check(st.featureCounts.reduce((a, c) => a + c, 0) === s.featurePoints, `${file}: texture ${i} scale ${si} featureCounts sum`);
      for (let gi = 0; gi < s.gamma.count; gi++) {
        let total = 0;
        for (let tile = 0; tile < tables.tiles; tile++) if (tables.used[tile]) total += tables.size(st.qualities[gi * tables.tiles + tile], tile);
        if (total !== st.totalSizes[gi]) {
          check(false, `${file}: texture ${i} scale ${si} D(Gamma_${gi}) = ${st.totalSizes[gi]}, recomputed ${total}`);
          break;
        }
      }
    });
  });
  (ext.textures ?? []).forEach((t, i) => {
    const rd = readTables(b, t).rd;
    const row = inspected.textures[i].rateDistortion;
    check(Boolean(rd) === Boolean(row), `${file}: texture ${i} rate-distortion tables present in both readers or neither`);
    if (rd && row) checkRateDistortion(file, i, t, readTables(b, t), row);
    const stream = inspected.textures[i].progressive;
    check(Boolean(t.progressive) === Boolean(stream), `${file}: texture ${i} progressive tiles present in both readers or neither`);
    if (t.progressive && stream) checkProgressive(file, i, b, t, readTables(b, t), stream);
  });
  console.log(`${failures === before ? 'ok  ' : 'FAIL'} ${file}: ${ext.levels.length} levels, ${(ext.textures ?? []).length} tiled texture(s)`);
}
console.log(failures ? `${failures} disagreement(s)` : `the reader agrees with inspect on ${files.length} bundle(s)`);
process.exit(failures ? 1 : 0);
