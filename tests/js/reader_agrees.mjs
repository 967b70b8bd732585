// Checks that the independent reader (texmesh_reader.mjs) agrees with `texmesh-gltf inspect --json` on
// every bundle given, and recomputes from the raw tables what the spec defines (D_i(Gamma) from sizes and
// the Gamma qualities; each level's indices inside its prefix; triangle counts from the index data).
// Usage: node reader_agrees.mjs CLI BUNDLE...   Exit 1 on any disagreement.
import { execFileSync } from 'node:child_process';
import { readBundle, readIndices, readTables } from './texmesh_reader.mjs';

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
  console.log(`${failures === before ? 'ok  ' : 'FAIL'} ${file}: ${ext.levels.length} levels, ${(ext.textures ?? []).length} tiled texture(s)`);
}
console.log(failures ? `${failures} disagreement(s)` : `the reader agrees with inspect on ${files.length} bundle(s)`);
process.exit(failures ? 1 : 0);
