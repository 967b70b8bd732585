// Geometry refined in place: the level blocks of the rank-ordered vertex array written into attributes
// allocated once at the target level's vertex count (a buffer attribute cannot grow once uploaded), each
// block into its own range; each level's indices overwrite the last in an index buffer allocated
// once as well, and the draw range follows them. Blocks
// and indices are read through GLTFLoader's parser (getDependency('accessor')), so compressed copies
// decode as three decodes them.
import * as THREE from 'three';

const THREE_NAMES = { POSITION: 'position', NORMAL: 'normal', TEXCOORD_0: 'uv', COLOR_0: 'color' };

export class LevelRefiner {
  constructor(parser, gltf, ext) {
    this.parser = parser;
    this.ext = ext;
    this.level = ext.fallbackLevel;
    this.capacity = 0; // vertices the attributes hold
    this.written = -1; // the finest level whose block is in the attributes
    this.attributes = null;
    // The three.js meshes of the extension's mesh, with their primitive's material index.
    const primitives = parser.json.meshes[ext.mesh].primitives;
    this.meshes = [];
    gltf.scene.traverse((object) => {
      const association = parser.associations.get(object);
      if (object.isMesh && association?.meshes === ext.mesh && association.primitives !== undefined)
        this.meshes.push({ mesh: object, material: primitives[association.primitives].material ?? -1 });
    });
  }

  vertexCount(level) {
    return this.ext.levels[level].vertexCount;
  }

  // Attributes and index buffers for `level`'s counts; the blocks already written are written again into
  // them (a finer level asked for later, when the camera came closer, needs larger ones).
  allocate(level) {
    if (this.vertexCount(level) <= this.capacity) return;
    this.capacity = this.vertexCount(level);
    const accessors = this.parser.json.accessors;
    this.attributes = {};
    for (const [name, accessor] of Object.entries(this.ext.levels[0].vertices)) {
      if (!THREE_NAMES[name]) continue;
      const itemSize = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 }[accessors[accessor].type];
      this.attributes[name] = new THREE.BufferAttribute(new Float32Array(this.capacity * itemSize), itemSize);
    }
    for (const entry of this.meshes) {
      let count = 0;
      for (let k = 0; k <= level; ++k)
        for (const p of this.ext.levels[k].primitives) if (p.material === entry.material) count = Math.max(count, accessors[p.indices].count);
      entry.index = new THREE.BufferAttribute(new Uint32Array(count), 1);
    }
    this.written = -1;
  }

  /** Writes the blocks up to `level` and shows it: its indices, its draw range. */
  async show(level) {
    this.allocate(level);
    for (let k = this.written + 1; k <= level; ++k) {
      const first = k === 0 ? 0 : this.vertexCount(k - 1);
      for (const [name, attribute] of Object.entries(this.attributes)) {
        const block = await this.parser.getDependency('accessor', this.ext.levels[k].vertices[name]);
        const size = attribute.itemSize;
        for (let i = 0; i < block.count; ++i) {
          const at = first + i;
          attribute.setX(at, block.getX(i));
          if (size > 1) attribute.setY(at, block.getY(i));
          if (size > 2) attribute.setZ(at, block.getZ(i));
          if (size > 3) attribute.setW(at, block.getW(i));
        }
        attribute.addUpdateRange(first * size, block.count * size);
        attribute.needsUpdate = true;
      }
      this.written = k;
    }
    for (const primitive of this.ext.levels[level].primitives) {
      const indices = await this.parser.getDependency('accessor', primitive.indices);
      for (const entry of this.meshes) {
        if (entry.material !== primitive.material) continue;
        const geometry = entry.mesh.geometry;
        if (geometry.index !== entry.index) {
          // New buffers for this geometry: disposing it makes the renderer free the GPU copies of the old
          // ones (the core's, or smaller ones of ours) instead of leaving them behind; ours upload next.
          geometry.dispose();
          for (const [name, attribute] of Object.entries(this.attributes)) geometry.setAttribute(THREE_NAMES[name], attribute);
          geometry.setIndex(entry.index);
        }
        for (let i = 0; i < indices.count; ++i) entry.index.array[i] = indices.getX(i);
        entry.index.clearUpdateRanges();
        entry.index.addUpdateRange(0, indices.count);
        entry.index.needsUpdate = true;
        geometry.setDrawRange(0, indices.count);
        geometry.computeBoundingSphere();
      }
    }
    this.level = level;
  }

  /** Triangles drawn now, over the extension's meshes. */
  drawnTriangles() {
    return this.meshes.reduce((sum, { mesh }) => sum + Math.min(mesh.geometry.drawRange.count, mesh.geometry.index?.count ?? 0) / 3, 0);
  }
}
