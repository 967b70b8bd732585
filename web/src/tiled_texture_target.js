// A tiled texture refined in place: one GPU texture at the full size (capped by the renderer's
// maxTextureSize and the page's memory budget), first filled with the fallback scaled up, then each tile
// spliced with its quality's shared JPEG tables, decoded off the main thread (createImageBitmap) and copied
// into its rectangle. Mipmaps are rebuilt once per batch of tiles, not per tile.
import * as THREE from 'three';

/** The standard JPEG a tile makes with its quality's tables: the tables without EOI, the tile without SOI. */
export function spliceJpeg(tables, tile) {
  const out = new Uint8Array(tables.length - 2 + tile.length - 2);
  out.set(tables.subarray(0, tables.length - 2), 0);
  out.set(tile.subarray(2), tables.length - 2);
  return out;
}

/** The scale at which a width x height texture fits maxSize and a budget of `budgetBytes` (RGBA8 with mipmaps). */
export function targetScale(width, height, maxSize, budgetBytes) {
  let scale = Math.min(1, maxSize / width, maxSize / height);
  const bytesAtScale = (s) => Math.ceil(width * s) * Math.ceil(height * s) * 4 * (4 / 3);
  if (budgetBytes > 0 && bytesAtScale(scale) > budgetBytes) scale *= Math.sqrt(budgetBytes / bytesAtScale(scale));
  return scale;
}

export class TiledTextureTarget {
  /**
   * @param {THREE.WebGLRenderer} renderer
   * @param {THREE.Texture} fallback the texture GLTFLoader made of the core's image
   * @param {{width:number,height:number}} size the full-resolution size in texels
   */
  constructor(renderer, fallback, size, budgetBytes) {
    this.renderer = renderer;
    this.scale = targetScale(size.width, size.height, renderer.capabilities.maxTextureSize, budgetBytes);
    this.width = Math.max(1, Math.round(size.width * this.scale));
    this.height = Math.max(1, Math.round(size.height * this.scale));
    const canvas = document.createElement('canvas');
    canvas.width = this.width;
    canvas.height = this.height;
    const context = canvas.getContext('2d');
    context.imageSmoothingQuality = 'high';
    context.drawImage(fallback.image, 0, 0, this.width, this.height);
    this.texture = new THREE.CanvasTexture(canvas);
    for (const key of ['flipY', 'colorSpace', 'wrapS', 'wrapT', 'magFilter', 'minFilter', 'anisotropy', 'channel'])
      this.texture[key] = fallback[key];
    this.texture.generateMipmaps = true;
    this.texture.name = `${fallback.name || 'texture'} (tiles)`;
    renderer.initTexture(this.texture); // on the GPU now, so every tile is a sub-image copy
    canvas.width = canvas.height = 1; // the GPU holds the texels; the canvas's are not needed again
    this.texture.image = { width: this.width, height: this.height };
    this.pending = [];
    this.fallback = fallback;
    this.materials = [];
  }

  /** Puts the target in place of the fallback on every material of `scene` that shows it. */
  showOn(scene) {
    scene.traverse((object) => {
      for (const material of [object.material].flat()) {
        if (material?.map !== this.fallback) continue;
        material.map = this.texture;
        material.needsUpdate = true;
        this.materials.push(material);
      }
    });
  }

  /** Decodes a spliced tile for its rectangle (in full-resolution texels); resolves to an ImageBitmap. */
  decode(jpeg, rect) {
    const x0 = Math.round(rect.x0 * this.scale), y0 = Math.round(rect.y0 * this.scale);
    const x1 = Math.round((rect.x0 + rect.width) * this.scale), y1 = Math.round((rect.y0 + rect.height) * this.scale);
    const options = { resizeWidth: Math.max(1, x1 - x0), resizeHeight: Math.max(1, y1 - y0), resizeQuality: 'high', colorSpaceConversion: 'none', premultiplyAlpha: 'none' };
    return createImageBitmap(new Blob([jpeg], { type: 'image/jpeg' }), options).then((bitmap) => ({ bitmap, x: x0, y: y0 }));
  }

  /** Queues a decoded tile; flush() copies the queue. */
  add(decoded) {
    this.pending.push(decoded);
  }

  /** Copies every queued tile into the texture, then rebuilds the mipmaps once. Returns the tiles copied. */
  flush() {
    const batch = this.pending;
    this.pending = [];
    batch.forEach(({ bitmap, x, y }, i) => {
      const source = new THREE.Texture(bitmap);
      source.flipY = this.texture.flipY;
      this.texture.mipmapsAutoUpdate = i === batch.length - 1; // three rebuilds mipmaps after the last copy only
      this.renderer.copyTextureToTexture(source, this.texture, null, new THREE.Vector2(x, y));
      bitmap.close();
    });
    this.texture.mipmapsAutoUpdate = true;
    return batch.length;
  }

  /** Frees the texture; the materials show the fallback again. */
  dispose() {
    for (const material of this.materials) material.map = this.fallback;
    for (const { bitmap } of this.pending) bitmap.close();
    this.pending = [];
    this.texture.dispose();
  }
}
