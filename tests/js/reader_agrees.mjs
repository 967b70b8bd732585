// Checks that the independent reader (texmesh_reader.mjs) agrees with `texmesh-gltf inspect --json` on
// every bundle given, and recomputes from the raw tables what the spec defines (D_i(Gamma) from sizes and
// the Gamma qualities; each level's indices inside its prefix; triangle counts from the index data; each
// lambda row's choices by the equal-slope rule, its bytes and its weighted PSNR).
// Usage: node reader_agrees.mjs CLI BUNDLE...   Exit 1 on any disagreement.
import { execFileSync } from 'node:child_process';
import { KEEP_FALLBACK, readBundle, readIndices, readTables } from './texmesh_reader.mjs';

const [cli, ...files] = process.argv.slice(2);
if (!cli || files.length === 0) {
  console.error('usage: node reader_agrees.mjs CLI BUNDLE...');
  process.exit(2);
}
let failures = 0;
const check = (ok, what) => {
  if (!ok) {
    failures++;
    console.log(`FAIL ${what}`);
  }
};
const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(a), Math.abs(b));

// Each row by the spec's rule: per used tile the choice of least E + lambda * bytes (the fallback costs no
// bytes; ties to the fallback, then the lower index), the row's bytes, and the weighted PSNR inspect shows.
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
  });
  console.log(`${failures === before ? 'ok  ' : 'FAIL'} ${file}: ${ext.levels.length} levels, ${(ext.textures ?? []).length} tiled texture(s)`);
}
console.log(failures ? `${failures} disagreement(s)` : `the reader agrees with inspect on ${files.length} bundle(s)`);
process.exit(failures ? 1 : 0);
